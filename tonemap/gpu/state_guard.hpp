// Saves the GL state the pipeline's passes change and puts it back, so that running the
// pipeline in someone else's context leaves their state as it was.
#pragma once

#include <glad/gl.h>

namespace tonemap::gpu {

class StateGuard {
 public:
  // Saves, then sets what the passes rely on: no blend, depth, stencil, scissor, culling or
  // rasterizer discard, full colour mask, filled polygons, no pixel buffers bound, tight
  // pixel store.
  StateGuard(const GladGLContext& gl, bool gles);
  ~StateGuard();
  StateGuard(const StateGuard&) = delete;
  StateGuard& operator=(const StateGuard&) = delete;

  static constexpr int kUnits = 8;  // texture units the passes use

 private:
  const GladGLContext& gl_;
  bool gles_;
  GLint program_ = 0, vao_ = 0, draw_fbo_ = 0, read_fbo_ = 0, active_texture_ = 0;
  GLint textures_[kUnits] = {}, samplers_[kUnits] = {};
  GLint viewport_[4] = {}, pack_buffer_ = 0, unpack_buffer_ = 0;
  GLint pack_alignment_ = 4, unpack_alignment_ = 4, pack_row_length_ = 0, unpack_row_length_ = 0;
  GLint unpack_skip_rows_ = 0, unpack_skip_pixels_ = 0, pack_skip_rows_ = 0, pack_skip_pixels_ = 0;
  GLint polygon_mode_[2] = {GL_FILL, GL_FILL};
  GLboolean color_mask_[4] = {GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE};
  // Per draw buffer where masks can differ by buffer (OpenGL 3.0, OpenGL ES 3.2).
  static constexpr int kMaskedBuffers = 8;
  int masked_buffers_ = 0;
  GLboolean buffer_masks_[kMaskedBuffers][4] = {};
  static constexpr GLenum kCapabilities[] = {GL_BLEND,
                                             GL_DEPTH_TEST,
                                             GL_STENCIL_TEST,
                                             GL_SCISSOR_TEST,
                                             GL_CULL_FACE,
                                             GL_RASTERIZER_DISCARD,
                                             GL_POLYGON_OFFSET_FILL,
                                             GL_SAMPLE_ALPHA_TO_COVERAGE,
                                             GL_SAMPLE_COVERAGE,
                                             GL_DITHER};
  GLboolean enabled_[sizeof(kCapabilities) / sizeof(kCapabilities[0])] = {};
  GLboolean framebuffer_srgb_ = GL_FALSE, color_logic_op_ = GL_FALSE;
  // Stencil state of each face (the local operator's selection sets it): func, ref, value
  // mask, fail, depth-fail, pass operations, write mask.
  struct StencilFace {
    GLint func = GL_ALWAYS, ref = 0, value_mask = -1, fail = GL_KEEP, depth_fail = GL_KEEP,
          pass = GL_KEEP, write_mask = -1;
  } stencil_[2];
  GLint renderbuffer_ = 0;
};

}  // namespace tonemap::gpu
