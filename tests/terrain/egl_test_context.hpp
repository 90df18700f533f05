// A GL 3.3 core context on EGL surfaceless (Mesa llvmpipe here) with a glad context loaded, for
// the terrain's GL tests; libtonemap's HeadlessContext does the same, but linking it would pull
// the whole tone-mapping library into these tests.
#pragma once

#include <glad/gl.h>

#include <string>

namespace terrain_test {

class EglContext {
 public:
  EglContext();  // throws std::runtime_error when no context can be made
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  const GladGLContext& gl() const { return gl_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  GladGLContext gl_{};
};

}  // namespace terrain_test
