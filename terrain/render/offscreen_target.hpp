// A framebuffer of our own with colour and depth renderbuffers, for what the renderer draws
// off screen: the crack check's key-coloured frames (RGBA8) and the tests' float frames.
#pragma once

#include <glad/gl.h>

namespace terrain::render {

class OffscreenTarget {
 public:
  // Leaves framebuffer 0 bound.
  OffscreenTarget(const GladGLContext& gl, int width, int height, GLenum colour_format);
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;
  GLuint framebuffer() const { return fbo_; }

 private:
  const GladGLContext& gl_;
  GLuint fbo_ = 0, colour_ = 0, depth_ = 0;
};

}  // namespace terrain::render
