#include "gpu/log_average.hpp"

#include <cfloat>
#include <stdexcept>
#include <string>

#include "gpu/compute_pass.hpp"
#include "gpu/program.hpp"

namespace tonemap::gpu {

LogAverageStage::LogAverageStage(Passes& passes)
    : passes_(passes),
      gl_(passes.gl),
      first_(passes.gl, version_header(passes.gles), "log_average.frag"),
      level_programs_(passes.gl, version_header(passes.gles), "log_average_levels.frag") {
  first_program(false, {});  // every pixel, linear input: a shader that does not build fails here
  level_programs_.get("#define MOMENTS 0\n");
  if (passes.compute) {
    try {
      compute_ = build_compute_program(gl_, passes.gles, "log_average.comp");
    } catch (const GpuError&) {
      compute_ = 0;  // the fragment pass serves
    }
  }
}

LogAverageStage::~LogAverageStage() {
  if (!gl_.DeleteProgram) return;
  set_steps(false);
  release_levels();
  gl_.DeleteProgram(compute_);
}

GLuint LogAverageStage::first_program(bool sampled, const FrameInput& input) {
  const std::string defines = "#define SAMPLES " + std::to_string(sampled ? samples_ : 0) +
                              "\n#define STEPS " + std::to_string(steps_ != 0) +
                              "\n#define MOMENTS " + std::to_string(moments_) + "\n" +
                              input_defines(input);
  return first_.get(defines);
}

void LogAverageStage::set_sampling(int samples) {
  if (samples < 0 || samples > 2 || kBlock % (samples ? samples : 1) != 0)
    throw std::invalid_argument("log-average sampling: 0 (every pixel), 1 or 2 a block side");
  samples_ = samples;
}

LogAverageStage::Level LogAverageStage::make_level(int width, int height) {
  Level level{make_float_target(gl_, width, height),
              make_texture(gl_, width, height, GL_RGBA32UI, GL_RGBA_INTEGER, GL_UNSIGNED_INT)};
  try {
    attach_color(
        gl_, level.stats, 1, level.counts,
        ("a " + std::to_string(width) + "x" + std::to_string(height) + " log-average level")
            .c_str());
  } catch (...) {
    gl_.DeleteTextures(1, &level.counts);
    release(gl_, level.stats);
    throw;
  }
  return level;
}

void LogAverageStage::release_levels() {
  for (Level& level : levels_) {
    gl_.DeleteTextures(1, &level.counts);
    gl_.DeleteTextures(1, &level.moments);
    release(gl_, level.stats);
  }
  levels_.clear();
}

void LogAverageStage::resize(int width, int height) {
  if (width == width_ && height == height_) return;
  const bool steps = steps_ != 0, moments = moments_;
  set_steps(false);
  set_moments(false);
  release_levels();
  int w = width, h = height;
  do {
    w = (w + kBlock - 1) / kBlock;
    h = (h + kBlock - 1) / kBlock;
    levels_.push_back(make_level(w, h));
  } while (w > 1 || h > 1);
  width_ = width;
  height_ = height;
  measured_ = false;
  set_steps(steps);
  set_moments(moments);
}

void LogAverageStage::attach_moments(Level& level) {
  level.moments =
      make_texture(gl_, level.stats.width, level.stats.height, GL_RGBA32F, GL_RGBA, GL_FLOAT);
  attach_color(gl_, level.stats, 2, level.moments, "a log-average level's moments");
}

void LogAverageStage::detach_attachment_2(const Target& target) {
  gl_.BindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_TEXTURE_2D, 0, 0);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  gl_.DrawBuffers(2, buffers);
}

void LogAverageStage::set_moments(bool on) {
  if (on && steps_) set_steps(false);
  if (levels_.empty()) {
    moments_ = on;  // the levels take them when they are made
    return;
  }
  if (on == moments_) return;
  moments_ = on;
  for (Level& level : levels_) {
    if (on) {
      try {
        attach_moments(level);
      } catch (...) {
        set_moments(false);
        throw;
      }
    } else if (level.moments) {
      detach_attachment_2(level.stats);
      gl_.DeleteTextures(1, &level.moments);
      level.moments = 0;
    }
  }
}

void LogAverageStage::set_steps(bool on) {
  if (on == (steps_ != 0) || levels_.empty()) return;
  if (on && moments_) set_moments(false);
  if (on) {
    steps_ = make_texture(gl_, blocks().width, blocks().height, GL_R32F, GL_RED, GL_FLOAT);
    try {
      attach_color(gl_, blocks(), 2, steps_, "the log-average's step target");
    } catch (...) {
      set_steps(false);
      throw;
    }
    return;
  }
  detach_attachment_2(blocks());
  gl_.DeleteTextures(1, &steps_);
  steps_ = 0;
}

bool LogAverageStage::set_path(Pipeline::ComputePath path) {
  path_ = path;
  measured_ = false;
  use_compute_ = path == Pipeline::ComputePath::Compute && compute_ != 0;
  return path != Pipeline::ComputePath::Compute || compute_ != 0;
}

// What both first passes read (the fragment pass also its block side).
void LogAverageStage::use_first(GLuint program, const FrameInput& input, float delta) {
  passes_.use(program);
  passes_.bind_texture(0, input.texture);
  gl_.Uniform1i(passes_.uniform(program, "u_input"), 0);
  gl_.Uniform2i(passes_.uniform(program, "u_size"), width_, height_);
  gl_.Uniform1i(passes_.uniform(program, "u_block"), kBlock);
  gl_.Uniform1f(passes_.uniform(program, "u_delta"), delta);
  gl_.Uniform1f(passes_.uniform(program, "u_largest_finite"), FLT_MAX);
  passes_.set_input_uniforms(program, input);
  gl_.Uniform1i(passes_.uniform(program, "u_step"), steps_ != 0);
}

void LogAverageStage::first_level_by_fragments(const FrameInput& input, float delta, bool sampled) {
  const GLuint program = first_program(sampled, input);
  use_first(program, input, delta);
  gl_.Uniform1ui(passes_.uniform(program, "u_frame"), frame_);
  passes_.draw_into(blocks());
}

// One work group of 8x8 invocations per block.
void LogAverageStage::first_level_by_compute(const FrameInput& input, float delta) {
  const ImageUnitsKept kept(gl_);
  use_first(compute_, input, delta);
  gl_.BindImageTexture(0, blocks().texture, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  gl_.BindImageTexture(1, levels_.front().counts, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32UI);
  if (steps_) gl_.BindImageTexture(2, steps_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
  gl_.DispatchCompute(static_cast<GLuint>(blocks().width), static_cast<GLuint>(blocks().height), 1);
  // What follows reads the level as a texture, or packs it from its framebuffer.
  gl_.MemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT |
                    GL_PIXEL_BUFFER_BARRIER_BIT);
  passes_.count();
}

void LogAverageStage::choose_path(const FrameInput& input, float delta) {
  if (path_ != Pipeline::ComputePath::Auto || measured_) return;
  measured_ = true;
  use_compute_ = compute_ && compute_is_faster(
                                 gl_, [&] { first_level_by_fragments(input, delta, false); },
                                 [&] { first_level_by_compute(input, delta); });
}

void LogAverageStage::run(const FrameInput& input, float delta, bool exact) {
  passes_.timer.begin(kName);
  ++frame_;
  // Steps (zones = auto) need every pixel; so does whatever the caller needs exactly. A small
  // frame is read whole: a sample of few blocks is a poor estimate (a 64x32 frame's 32 blocks
  // moved the 8-zone result by 4-8 % RMS) and reading it all costs little.
  const bool sampled = samples_ > 0 && !exact && steps_ == 0 &&
                       static_cast<long long>(input.width) * input.height >= kMinSampledPixels;
  if (sampled) {
    first_level_by_fragments(input, delta, true);
  } else if (use_compute_ && !moments_) {
    first_level_by_compute(input, delta);
  } else {
    first_level_by_fragments(input, delta, false);
  }
  sampled_ = sampled;
  const GLuint levels_program =
      level_programs_.get("#define MOMENTS " + std::to_string(moments_) + "\n");
  passes_.use(levels_program);
  gl_.Uniform1i(passes_.uniform(levels_program, "u_stats"), 0);
  gl_.Uniform1i(passes_.uniform(levels_program, "u_counts"), 1);
  gl_.Uniform1i(passes_.uniform(levels_program, "u_moments"), 2);
  gl_.Uniform1i(passes_.uniform(levels_program, "u_block"), kBlock);
  for (size_t i = 1; i < levels_.size(); ++i) {
    passes_.bind_texture(0, levels_[i - 1].stats.texture);
    passes_.bind_texture(1, levels_[i - 1].counts);
    passes_.bind_texture(2, levels_[i - 1].moments);
    gl_.Uniform2i(passes_.uniform(levels_program, "u_size"), levels_[i - 1].stats.width,
                  levels_[i - 1].stats.height);
    passes_.draw_into(levels_[i].stats);
  }
}

}  // namespace tonemap::gpu
