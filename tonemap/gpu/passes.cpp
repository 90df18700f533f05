#include "gpu/passes.hpp"

#include "gpu/program.hpp"

namespace tonemap::gpu {

std::string input_defines(const FrameInput& frame) {
  return "#define INPUT_SRGB " + std::to_string(frame.srgb) + "\n#define INPUT_EXPAND " +
         std::to_string(frame.expansion.has_value()) + "\n";
}

void Passes::set_input_uniforms(GLuint program, const FrameInput& frame) const {
  const Expansion e = frame.expansion.value_or(Expansion{});
  gl.Uniform1f(uniform(program, "u_peak_over_white"), static_cast<float>(e.peak / e.white));
  gl.Uniform1f(uniform(program, "u_inverse_white_squared"),
               static_cast<float>(1.0 / (e.white * e.white)));
  gl.Uniform1i(uniform(program, "u_input_srgb"), frame.srgb);  // the compute pass's
  gl.Uniform1i(uniform(program, "u_input_expand"), frame.expansion.has_value());
}

GLuint OcclusionQueries::begin(const GladGLContext& gl, bool gles) {
  if (used_ == static_cast<int>(queries_.size())) {
    GLuint q = 0;
    gl.GenQueries(1, &q);
    queries_.push_back(q);
  }
  const GLuint q = queries_[used_++];
  gl.BeginQuery(gles ? GL_ANY_SAMPLES_PASSED : GL_SAMPLES_PASSED, q);
  return q;
}

void OcclusionQueries::end(const GladGLContext& gl, bool gles) {
  gl.EndQuery(gles ? GL_ANY_SAMPLES_PASSED : GL_SAMPLES_PASSED);
}

void OcclusionQueries::release(const GladGLContext& gl) {
  if (!queries_.empty()) gl.DeleteQueries(static_cast<GLsizei>(queries_.size()), queries_.data());
  queries_.clear();
  used_ = 0;
}

Passes::Passes(const GladGLContext& gl_in, bool gles_in)
    : gl(gl_in),
      gles(gles_in),
      conditional(gles ? gl.NV_conditional_render && gl.BeginConditionalRenderNV
                       : gl.BeginConditionalRender != nullptr),
      inverted(!gles && gl.VERSION_4_5),
      compute(has_compute(gl, gles)),
      timer(gl) {
  gl.GenVertexArrays(1, &vao_);
}

Passes::~Passes() {
  if (gl.DeleteVertexArrays) gl.DeleteVertexArrays(1, &vao_);
}

void Passes::start_frame(OcclusionQueries& queries) {
  queries_ = &queries;
  queries.reset();
  counts_.assign(1, 0);
  region_open_ = false;
  gl.BindVertexArray(vao_);
}

void Passes::bind_vertex_array() const {
  gl.BindVertexArray(vao_);
}

void Passes::bind_texture(int unit, GLuint texture) const {
  gl.ActiveTexture(GL_TEXTURE0 + unit);
  gl.BindTexture(GL_TEXTURE_2D, texture);
}

void Passes::draw_into(const Target& target) {
  gl.BindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  gl.Viewport(0, 0, target.width, target.height);
  gl.DrawArrays(GL_TRIANGLES, 0, 3);
  ++counts_.back();
}

void Passes::begin_region(GLuint query) {
  end_region();
  counts_.push_back(0);
  if (!conditional) return;
  if (gles) {
    gl.BeginConditionalRenderNV(query, GL_QUERY_WAIT_NV);
  } else {
    gl.BeginConditionalRender(query, GL_QUERY_WAIT);
  }
  region_open_ = true;
}

void Passes::end_region() {
  if (!region_open_) return;
  (gles ? gl.EndConditionalRenderNV : gl.EndConditionalRender)();
  region_open_ = false;
}

}  // namespace tonemap::gpu
