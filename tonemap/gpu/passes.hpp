// What every pass of a frame goes through, whatever its stage: the pipeline's GL entry
// points, the empty vertex array of the full-screen triangle, the passes counted per
// conditional region, the occlusion queries of the frame and the stage timer.
#pragma once

#include <glad/gl.h>

#include <optional>
#include <string>
#include <vector>

#include "gpu/stage_timer.hpp"
#include "gpu/targets.hpp"
#include "tonemap/expand.hpp"

namespace tonemap::gpu {

// A frame's occlusion queries (zones = auto), reused frame after frame: GL counts samples,
// ES only whether any passed.
class OcclusionQueries {
 public:
  GLuint begin(const GladGLContext& gl, bool gles);
  void end(const GladGLContext& gl, bool gles);
  void reset() { used_ = 0; }
  void release(const GladGLContext& gl);
  int used() const { return used_; }
  bool empty() const { return queries_.empty(); }
  GLuint operator[](int i) const { return queries_[i]; }

 private:
  std::vector<GLuint> queries_;
  int used_ = 0;
};

// What a frame's passes read: the program's frame or our upload, linear radiance or
// sRGB-encoded display values, which each pass that reads it decodes, and expands where
// `expansion` is set (shaders/frame_input.glsl).
struct FrameInput {
  GLuint texture = 0;
  int width = 0, height = 0;
  bool srgb = false;
  std::optional<Expansion> expansion;  // 8-bit display values expanded to radiance
};

// frame_input.glsl's defines for `frame`: INPUT_SRGB and INPUT_EXPAND.
std::string input_defines(const FrameInput& frame);

class Passes {
 public:
  // Reads what the context offers (conditional rendering, compute shaders); makes the VAO.
  Passes(const GladGLContext& gl, bool gles);
  ~Passes();
  Passes(const Passes&) = delete;
  Passes& operator=(const Passes&) = delete;

  const GladGLContext& gl;
  const bool gles;
  // Conditional rendering (OpenGL 3.3, or ES with NV_conditional_render), and its inverted
  // modes (OpenGL 4.5).
  const bool conditional;
  const bool inverted;
  const bool compute;  // compute shaders (OpenGL 4.3, OpenGL ES 3.1)
  StageTimer timer;

  // A new frame: pass counts start again, occlusion queries come from `queries`.
  void start_frame(OcclusionQueries& queries);
  // Counting only (trial runs, read-backs): passes are not the frame's.
  void forget_passes() { counts_.assign(1, 0); }

  void use(GLuint program) const { gl.UseProgram(program); }
  // For draws outside a frame (start_frame binds it).
  void bind_vertex_array() const;
  GLint uniform(GLuint program, const char* name) const {
    return gl.GetUniformLocation(program, name);
  }
  void bind_texture(int unit, GLuint texture) const;
  // frame_input.glsl's uniforms for `frame` into `program`, in use.
  void set_input_uniforms(GLuint program, const FrameInput& frame) const;
  // One full-screen triangle into `target` (its whole size), counted.
  void draw_into(const Target& target);
  // A pass drawn or dispatched otherwise (compute), counted.
  void count() { ++counts_.back(); }
  void count_unconditional() { ++counts_.front(); }

  // What follows, up to the next region, runs only if `query` counted samples: on the GPU,
  // without the CPU waiting for it. Without conditional rendering everything runs.
  void begin_region(GLuint query);
  void end_region();
  // Drops the last region's count (a region whose passes are counted elsewhere).
  void drop_region() { counts_.pop_back(); }
  // The passes of this frame: [0] unconditional, [r + 1] in conditional region r.
  const std::vector<int>& counts() const { return counts_; }

  // The frame's next occlusion query, begun (GL: samples; ES: any sample), and its end.
  GLuint begin_occlusion() { return queries_->begin(gl, gles); }
  void end_occlusion() { queries_->end(gl, gles); }

 private:
  GLuint vao_ = 0;
  std::vector<int> counts_ = {0};
  bool region_open_ = false;
  OcclusionQueries* queries_ = nullptr;
};

}  // namespace tonemap::gpu
