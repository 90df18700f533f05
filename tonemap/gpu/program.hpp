// GLSL programs from the embedded shaders/, with the version header chosen at run time.
#pragma once

#include <glad/gl.h>

#include <map>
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

namespace tonemap::gpu {

// The variants of one shader a stage compiles for the configurations frames use (by their
// defines), kept while frames use them: a variant the frame just ended did not use goes, so
// that what a configuration no longer needs does not stay (a program is cheap to build again
// when it comes back).
class ProgramVariants {
 public:
  ProgramVariants(const GladGLContext& gl, std::string header, std::string shader)
      : gl_(gl), header_(std::move(header)), shader_(std::move(shader)) {}
  ~ProgramVariants();
  ProgramVariants(const ProgramVariants&) = delete;
  ProgramVariants& operator=(const ProgramVariants&) = delete;

  // The program for `defines`, built the first time; throws GpuError as build_program does.
  GLuint get(const std::string& defines);
  // The frame ends: the variants it did not use are deleted.
  void end_frame();

 private:
  struct Variant {
    GLuint program = 0;
    unsigned frame = 0;  // the last frame that used it
  };
  const GladGLContext& gl_;
  std::string header_, shader_;
  std::map<std::string, Variant> variants_;
  unsigned frame_ = 0;
};

}  // namespace tonemap::gpu
