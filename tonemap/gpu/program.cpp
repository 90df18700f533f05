#include "gpu/program.hpp"

#include <algorithm>
#include <initializer_list>
#include <vector>

#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

std::string version_header(bool gles) {
  return gles ? "#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp "
                "sampler2D;\nprecision highp usampler2D;\n"
              : "#version 330 core\n";
}

namespace {

// The driver's log of a shader or program (GetShaderiv/GetShaderInfoLog or the Program pair).
template <typename GetIv, typename GetLog>
std::string info_log(GLuint object, GetIv get_iv, GetLog get_log) {
  GLint length = 0;
  get_iv(object, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<size_t>(std::max(length, 0)) + 1);
  get_log(object, length, nullptr, log.data());
  return log.data();
}

// `object` when its `status` (GL_COMPILE_STATUS, GL_LINK_STATUS) holds; else it is deleted
// and `failure` thrown with the driver's log.
template <typename GetIv, typename GetLog, typename Delete>
GLuint checked(GLuint object, GLenum status, GetIv get_iv, GetLog get_log, Delete destroy,
               const std::string& failure) {
  GLint ok = GL_FALSE;
  get_iv(object, status, &ok);
  if (ok) return object;
  const std::string log = info_log(object, get_iv, get_log);
  destroy(object);
  throw GpuError(failure + ": " + log);
}

GLuint compile(const GladGLContext& gl, GLenum type, const std::string& source,
               std::string_view name) {
  const GLuint shader = gl.CreateShader(type);
  const char* text = source.c_str();
  gl.ShaderSource(shader, 1, &text, nullptr);
  gl.CompileShader(shader);
  return checked(shader, GL_COMPILE_STATUS, gl.GetShaderiv, gl.GetShaderInfoLog, gl.DeleteShader,
                 "shader " + std::string(name) + " does not compile");
}

// Links `program` from its attached `shaders`, then frees them (a linked program needs them
// no more); returns it, or deletes it and throws with the driver's log.
GLuint link(const GladGLContext& gl, GLuint program, std::initializer_list<GLuint> shaders,
            std::string_view name) {
  gl.LinkProgram(program);
  for (GLuint shader : shaders) {
    gl.DetachShader(program, shader);
    gl.DeleteShader(shader);
  }
  return checked(program, GL_LINK_STATUS, gl.GetProgramiv, gl.GetProgramInfoLog, gl.DeleteProgram,
                 "shader " + std::string(name) + " does not link");
}

}  // namespace

GLuint build_program(const GladGLContext& gl, const std::string& header,
                     std::string_view fragment) {
  const std::string_view vertex_text = shader_source("fullscreen.vert");
  const std::string_view fragment_text = shader_source(fragment);
  if (vertex_text.empty() || fragment_text.empty())
    throw GpuError("shader " + std::string(fragment) + " is missing");
  const GLuint vs =
      compile(gl, GL_VERTEX_SHADER, header + std::string(vertex_text), "fullscreen.vert");
  GLuint fs = 0;
  try {
    fs = compile(gl, GL_FRAGMENT_SHADER,
                 header + std::string(shader_source("common.glsl")) + std::string(fragment_text),
                 fragment);
  } catch (...) {
    gl.DeleteShader(vs);
    throw;
  }
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  return link(gl, program, {vs, fs}, fragment);
}

bool has_compute(const GladGLContext& gl, bool gles) {
  return (gles ? gl.ES_VERSION_3_1 : gl.VERSION_4_3) && gl.DispatchCompute && gl.BindImageTexture &&
         gl.MemoryBarrier;
}

std::string compute_header(bool gles) {
  return gles ? "#version 310 es\nprecision highp float;\nprecision highp int;\nprecision highp "
                "sampler2D;\nprecision highp usampler2D;\n"
              : "#version 430 core\n";
}

GLuint build_compute_program(const GladGLContext& gl, bool gles, std::string_view compute,
                             std::string_view defines) {
  const std::string_view text = shader_source(compute);
  if (text.empty()) throw GpuError("shader " + std::string(compute) + " is missing");
  const GLuint shader = compile(gl, GL_COMPUTE_SHADER,
                                compute_header(gles) + std::string(defines) +
                                    std::string(shader_source("common.glsl")) + std::string(text),
                                compute);
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, shader);
  return link(gl, program, {shader}, compute);
}

}  // namespace tonemap::gpu
