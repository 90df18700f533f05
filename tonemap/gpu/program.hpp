// GLSL programs from the embedded shaders/, with the version header chosen at run time.
#pragma once

#include <glad/gl.h>

#include <string>
#include <string_view>

namespace tonemap::gpu {

// The text of shaders/<name>, embedded at build time; empty if there is no such file.
std::string_view shader_source(std::string_view name);

// "#version 330 core" for OpenGL, "#version 300 es" with high precision for OpenGL ES.
std::string version_header(bool gles);

// Compiles fullscreen.vert with `fragment` (its `#include "x.glsl"` lines replaced by those
// files) and links them; throws GpuError with the driver's log and the files it numbers.
GLuint build_program(const GladGLContext& gl, const std::string& header, std::string_view fragment);

// Whether the context runs compute shaders (OpenGL 4.3, OpenGL ES 3.1), and their header.
bool has_compute(const GladGLContext& gl, bool gles);
std::string compute_header(bool gles);

// Compiles `compute` (`defines` first, includes as for build_program) into a program; throws
// GpuError with the log.
GLuint build_compute_program(const GladGLContext& gl, bool gles, std::string_view compute,
                             std::string_view defines = {});

}  // namespace tonemap::gpu
