#include "gpu/state_guard.hpp"

#include <cstddef>
#include <initializer_list>

namespace tonemap::gpu {

StateGuard::StateGuard(const GladGLContext& gl, bool gles) : gl_(gl), gles_(gles) {
  gl.GetIntegerv(GL_CURRENT_PROGRAM, &program_);
  gl.GetIntegerv(GL_VERTEX_ARRAY_BINDING, &vao_);
  gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fbo_);
  gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fbo_);
  gl.GetIntegerv(GL_ACTIVE_TEXTURE, &active_texture_);
  for (int u = 0; u < kUnits; ++u) {
    gl.ActiveTexture(GL_TEXTURE0 + u);
    gl.GetIntegerv(GL_TEXTURE_BINDING_2D, &textures_[u]);
    gl.GetIntegerv(GL_SAMPLER_BINDING, &samplers_[u]);
    gl.BindSampler(u, 0);  // the passes rely on each texture's own parameters
  }
  gl.GetIntegerv(GL_VIEWPORT, viewport_);
  gl.GetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &pack_buffer_);
  gl.GetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &unpack_buffer_);
  gl.GetIntegerv(GL_PACK_ALIGNMENT, &pack_alignment_);
  gl.GetIntegerv(GL_UNPACK_ALIGNMENT, &unpack_alignment_);
  gl.GetIntegerv(GL_PACK_ROW_LENGTH, &pack_row_length_);
  gl.GetIntegerv(GL_UNPACK_ROW_LENGTH, &unpack_row_length_);
  gl.GetIntegerv(GL_PACK_SKIP_ROWS, &pack_skip_rows_);
  gl.GetIntegerv(GL_PACK_SKIP_PIXELS, &pack_skip_pixels_);
  gl.GetIntegerv(GL_UNPACK_SKIP_ROWS, &unpack_skip_rows_);
  gl.GetIntegerv(GL_UNPACK_SKIP_PIXELS, &unpack_skip_pixels_);
  gl.GetBooleanv(GL_COLOR_WRITEMASK, color_mask_);
  if (gl.ColorMaski && gl.GetBooleani_v && (!gles || gl.ES_VERSION_3_2)) {
    GLint buffers = 0;
    gl.GetIntegerv(GL_MAX_DRAW_BUFFERS, &buffers);
    masked_buffers_ = buffers < kMaskedBuffers ? buffers : kMaskedBuffers;
    for (int i = 0; i < masked_buffers_; ++i)
      gl.GetBooleani_v(GL_COLOR_WRITEMASK, static_cast<GLuint>(i), buffer_masks_[i]);
  }
  const GLenum names[2][7] = {
      {GL_STENCIL_FUNC, GL_STENCIL_REF, GL_STENCIL_VALUE_MASK, GL_STENCIL_FAIL,
       GL_STENCIL_PASS_DEPTH_FAIL, GL_STENCIL_PASS_DEPTH_PASS, GL_STENCIL_WRITEMASK},
      {GL_STENCIL_BACK_FUNC, GL_STENCIL_BACK_REF, GL_STENCIL_BACK_VALUE_MASK, GL_STENCIL_BACK_FAIL,
       GL_STENCIL_BACK_PASS_DEPTH_FAIL, GL_STENCIL_BACK_PASS_DEPTH_PASS,
       GL_STENCIL_BACK_WRITEMASK}};
  for (int f = 0; f < 2; ++f) {
    StencilFace& s = stencil_[f];
    GLint* values[7] = {&s.func,       &s.ref,  &s.value_mask, &s.fail,
                        &s.depth_fail, &s.pass, &s.write_mask};
    for (int i = 0; i < 7; ++i) gl.GetIntegerv(names[f][i], values[i]);
  }
  gl.GetIntegerv(GL_RENDERBUFFER_BINDING, &renderbuffer_);
  for (size_t i = 0; i < sizeof(kCapabilities) / sizeof(kCapabilities[0]); ++i) {
    enabled_[i] = gl.IsEnabled(kCapabilities[i]);
    gl.Disable(kCapabilities[i]);
  }
  if (!gles) {
    gl.GetIntegerv(GL_POLYGON_MODE, polygon_mode_);
    framebuffer_srgb_ = gl.IsEnabled(GL_FRAMEBUFFER_SRGB);
    color_logic_op_ = gl.IsEnabled(GL_COLOR_LOGIC_OP);
    gl.PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    gl.Disable(GL_FRAMEBUFFER_SRGB);
    gl.Disable(GL_COLOR_LOGIC_OP);
  }
  gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  for (GLenum p : {GL_PACK_ROW_LENGTH, GL_UNPACK_ROW_LENGTH, GL_PACK_SKIP_ROWS, GL_PACK_SKIP_PIXELS,
                   GL_UNPACK_SKIP_ROWS, GL_UNPACK_SKIP_PIXELS}) {
    gl.PixelStorei(p, 0);
  }
}

StateGuard::~StateGuard() {
  const GladGLContext& gl = gl_;
  for (size_t i = 0; i < sizeof(kCapabilities) / sizeof(kCapabilities[0]); ++i) {
    (enabled_[i] ? gl.Enable : gl.Disable)(kCapabilities[i]);
  }
  if (!gles_) {
    gl.PolygonMode(GL_FRONT_AND_BACK, static_cast<GLenum>(polygon_mode_[0]));
    (framebuffer_srgb_ ? gl.Enable : gl.Disable)(GL_FRAMEBUFFER_SRGB);
    (color_logic_op_ ? gl.Enable : gl.Disable)(GL_COLOR_LOGIC_OP);
  }
  gl.ColorMask(color_mask_[0], color_mask_[1], color_mask_[2], color_mask_[3]);
  for (int i = 0; i < masked_buffers_; ++i) {
    const GLboolean* m = buffer_masks_[i];
    gl.ColorMaski(static_cast<GLuint>(i), m[0], m[1], m[2], m[3]);
  }
  for (int f = 0; f < 2; ++f) {
    const StencilFace& s = stencil_[f];
    const GLenum face = f == 0 ? GL_FRONT : GL_BACK;
    gl.StencilFuncSeparate(face, static_cast<GLenum>(s.func), s.ref,
                           static_cast<GLuint>(s.value_mask));
    gl.StencilOpSeparate(face, static_cast<GLenum>(s.fail), static_cast<GLenum>(s.depth_fail),
                         static_cast<GLenum>(s.pass));
    gl.StencilMaskSeparate(face, static_cast<GLuint>(s.write_mask));
  }
  gl.BindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(renderbuffer_));
  gl.PixelStorei(GL_PACK_ALIGNMENT, pack_alignment_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, unpack_alignment_);
  gl.PixelStorei(GL_PACK_ROW_LENGTH, pack_row_length_);
  gl.PixelStorei(GL_UNPACK_ROW_LENGTH, unpack_row_length_);
  gl.PixelStorei(GL_PACK_SKIP_ROWS, pack_skip_rows_);
  gl.PixelStorei(GL_PACK_SKIP_PIXELS, pack_skip_pixels_);
  gl.PixelStorei(GL_UNPACK_SKIP_ROWS, unpack_skip_rows_);
  gl.PixelStorei(GL_UNPACK_SKIP_PIXELS, unpack_skip_pixels_);
  gl.BindBuffer(GL_PIXEL_PACK_BUFFER, static_cast<GLuint>(pack_buffer_));
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, static_cast<GLuint>(unpack_buffer_));
  gl.Viewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
  for (int u = 0; u < kUnits; ++u) {
    gl.ActiveTexture(GL_TEXTURE0 + u);
    gl.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(textures_[u]));
    gl.BindSampler(u, static_cast<GLuint>(samplers_[u]));
  }
  gl.ActiveTexture(static_cast<GLenum>(active_texture_));
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_fbo_));
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_fbo_));
  gl.BindVertexArray(static_cast<GLuint>(vao_));
  gl.UseProgram(static_cast<GLuint>(program_));
}

}  // namespace tonemap::gpu
