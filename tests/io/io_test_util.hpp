// What the I/O tests share.
#pragma once

#include <functional>
#include <string>

#include "tonemap/io.hpp"

namespace test {

// The message of the IoError `f` throws, or "(no error)".
inline std::string io_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const tonemap::IoError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace test
