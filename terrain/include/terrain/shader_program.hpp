// The terrain's GLSL (shaders/terrain/, embedded at build time) and the programs made of it.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

struct GladGLContext;

namespace terrain {

struct ShaderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The text of shaders/terrain/<name>; empty if there is no such file.
std::string_view shader_source(std::string_view name);

// Compiles shaders/terrain/<vertex> and <fragment> after `header` (the #version line and any
// defines), their `#include "x.glsl"` lines replaced by those files, and links them; throws
// ShaderError with the driver's log. The caller deletes the program.
unsigned build_program(const GladGLContext& gl, std::string_view vertex, std::string_view fragment,
                       const std::string& header = "#version 330 core\n");

}  // namespace terrain
