// GL and EGL error and status codes as they are documented: 0x0506, not 1286.
#pragma once

#include <cstdio>
#include <string>

namespace tonemap::gpu {

inline std::string hex_code(unsigned code) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04x", code);
  return text;
}

}  // namespace tonemap::gpu
