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

// A shader's text with its `#include "name.glsl"` lines replaced by those files, each file
// once; `#line` directives number the files (0: the shader itself) so that the driver's log
// points into the right one, and `files` lists them in that order.
std::string expand(std::string_view name, std::vector<std::string>& files) {
  const std::string_view text = shader_source(name);
  if (text.empty()) throw GpuError("shader " + std::string(name) + " is missing");
  const int number = static_cast<int>(files.size());
  files.emplace_back(name);
  std::string out = "#line 1 " + std::to_string(number) + "\n";
  int line = 0;
  for (size_t at = 0; at < text.size();) {
    const size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view row = text.substr(at, end - at);
    at = end + 1;
    ++line;
    constexpr std::string_view kInclude = "#include \"";
    if (row.substr(0, kInclude.size()) != kInclude) {
      out.append(row).append("\n");
      continue;
    }
    const size_t close = row.find('"', kInclude.size());
    if (close == std::string_view::npos)
      throw GpuError("shader " + std::string(name) + " line " + std::to_string(line) +
                     ": an #include without its closing quote");
    const std::string included(row.substr(kInclude.size(), close - kInclude.size()));
    if (std::find(files.begin(), files.end(), included) == files.end())
      out += expand(included, files);
    out += "#line " + std::to_string(line + 1) + " " + std::to_string(number) + "\n";
  }
  return out;
}

// "0 = a.frag, 1 = luminance.glsl": which file each source number of a log is.
std::string legend(const std::vector<std::string>& files) {
  std::string out;
  for (size_t i = 0; i < files.size(); ++i)
    out += (i ? ", " : "") + std::to_string(i) + " = " + files[i];
  return out;
}

// Compiles `prefix` (the version header and defines) followed by `name` with its includes.
GLuint compile(const GladGLContext& gl, GLenum type, const std::string& prefix,
               std::string_view name) {
  std::vector<std::string> files;
  const std::string source = prefix + expand(name, files);
  const GLuint shader = gl.CreateShader(type);
  const char* text = source.c_str();
  gl.ShaderSource(shader, 1, &text, nullptr);
  gl.CompileShader(shader);
  return checked(shader, GL_COMPILE_STATUS, gl.GetShaderiv, gl.GetShaderInfoLog, gl.DeleteShader,
                 "shader " + std::string(name) + " does not compile (files " + legend(files) + ")");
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
  const GLuint vs = compile(gl, GL_VERTEX_SHADER, header, "fullscreen.vert");
  GLuint fs = 0;
  try {
    fs = compile(gl, GL_FRAGMENT_SHADER, header, fragment);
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
  const GLuint shader =
      compile(gl, GL_COMPUTE_SHADER, compute_header(gles) + std::string(defines), compute);
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, shader);
  return link(gl, program, {shader}, compute);
}

ProgramVariants::~ProgramVariants() {
  if (!gl_.DeleteProgram) return;
  for (const auto& [defines, variant] : variants_) gl_.DeleteProgram(variant.program);
}

GLuint ProgramVariants::get(const std::string& defines) {
  auto found = variants_.find(defines);
  if (found == variants_.end()) {
    const GLuint program = build_program(gl_, header_ + defines, shader_);
    found = variants_.emplace(defines, Variant{program, frame_}).first;
  }
  found->second.frame = frame_;
  return found->second.program;
}

void ProgramVariants::end_frame() {
  for (auto it = variants_.begin(); it != variants_.end();) {
    if (it->second.frame != frame_) {
      gl_.DeleteProgram(it->second.program);
      it = variants_.erase(it);
    } else {
      ++it;
    }
  }
  ++frame_;
}

}  // namespace tonemap::gpu
