#include "terrain/shader_program.hpp"

#include <glad/gl.h>

#include <vector>

namespace terrain {

namespace {

// `name`'s text with its includes expanded (one level deep is all shaders/terrain/ uses, but
// nesting works; a file included twice is an error, as a cycle would be).
std::string expand(std::string_view name, std::vector<std::string>& seen) {
  for (const auto& s : seen)
    if (s == name) throw ShaderError("shaders/terrain/" + std::string(name) + " included twice");
  seen.emplace_back(name);
  const std::string_view text = shader_source(name);
  if (text.empty()) throw ShaderError("no shader shaders/terrain/" + std::string(name));
  std::string out;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    constexpr std::string_view kInclude = "#include \"";
    if (line.starts_with(kInclude)) {
      const size_t close = line.find('"', kInclude.size());
      if (close == std::string_view::npos)
        throw ShaderError(std::string(name) + ": an #include without its closing quote");
      out += expand(line.substr(kInclude.size(), close - kInclude.size()), seen);
    } else {
      out += line;
      out += '\n';
    }
    pos = end + 1;
  }
  return out;
}

GLuint compile(const GladGLContext& gl, GLenum type, std::string_view name,
               const std::string& header) {
  std::vector<std::string> seen;
  const std::string text = header + expand(name, seen);
  const GLuint shader = gl.CreateShader(type);
  const char* src = text.c_str();
  gl.ShaderSource(shader, 1, &src, nullptr);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
    gl.DeleteShader(shader);
    throw ShaderError("shaders/terrain/" + std::string(name) + " does not compile: " + log);
  }
  return shader;
}

}  // namespace

unsigned build_program(const GladGLContext& gl, std::string_view vertex, std::string_view fragment,
                       const std::string& header) {
  const GLuint vs = compile(gl, GL_VERTEX_SHADER, vertex, header);
  GLuint fs = 0;
  try {
    fs = compile(gl, GL_FRAGMENT_SHADER, fragment, header);
  } catch (...) {
    gl.DeleteShader(vs);
    throw;
  }
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
    gl.DeleteProgram(program);
    throw ShaderError("shaders/terrain/" + std::string(vertex) + " + " + std::string(fragment) +
                      " do not link: " + log);
  }
  return program;
}

}  // namespace terrain
