#include "gpu/sampled_operator.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <string>

#include "tonemap/operator_frame.hpp"
#include "tonemap/parameters.hpp"
#include "tonemap/text_values.hpp"

namespace tonemap::gpu {

namespace {

constexpr int kRowSlots = 256;  // slots a row of the sample target and of the box texture
// A slot's buffer: the adapted state (l, exp(l), max Lw, l*), the log-average stage's result
// (sum, min, max, largest channel) and moments (sum of Lw, smallest positive Lw), 4 floats
// each, then the samples.
constexpr size_t kHeaderFloats = 12;

int rows_for(size_t slots) {
  return static_cast<int>((slots + kRowSlots - 1) / kRowSlots);
}

}  // namespace

void SampledOperator::validate() const {
  if (name.empty()) return;  // Reinhard's operator: nothing of this is read
  operators::operator_info(name);
  sampling.validate();
  if (sampling.strategy == sampling::Strategy::Exact) {
    throw ParameterError(
        "sampling: exact runs the operator on every pixel, on the CPU only; expected halton, "
        "downsample or random");
  }
  if (segments < 1 || segments > kMaxSegments) {
    throw ParameterError("segments: " + std::to_string(segments) +
                         " is invalid (out of range; expected an integer from 1 to " +
                         std::to_string(kMaxSegments) + ")");
  }
  if (!(std::isfinite(input_scale) && input_scale > 0)) {
    throw ParameterError("input_scale: " + shortest(input_scale) +
                         " is invalid (expected a number > 0)");
  }
}

SampledOperator SampledOperator::named(const std::string& name,
                                       const operators::OperatorValues& all,
                                       const sampling::SamplingParams& sampling, int segments,
                                       double input_scale) {
  SampledOperator op;
  if (name.empty() || name == "reinhard") return op;
  op.name = name;
  op.values = operator_values_for(name, all);
  op.sampling = sampling;
  op.segments = segments;
  op.input_scale = input_scale;
  return op;
}

SampledOperatorStage::SampledOperatorStage(Passes& passes)
    : passes_(passes),
      gl_(passes.gl),
      programs_(passes.gl, version_header(passes.gles), "sample_luminance.frag") {
  programs_.get(input_defines({}));  // a shader that does not build fails here
  lookup_.table = make_texture(gl_, kTableSide, kTableSide, GL_RG32F, GL_RG, GL_FLOAT);
}

SampledOperatorStage::~SampledOperatorStage() {
  if (!gl_.DeleteProgram) return;
  for (Slot& slot : slots_ring_) {
    if (slot.fence) gl_.DeleteSync(slot.fence);
    gl_.DeleteBuffers(1, &slot.buffer);
  }
  release(gl_, samples_);
  gl_.DeleteTextures(1, &rect_texture_);
  gl_.DeleteTextures(1, &lookup_.table);
}

void SampledOperatorStage::configure(const SampledOperator& op, const ToneMapParams& reinhard) {
  op.validate();
  operator_ = operators::make_operator(op.name, op.values, reinhard);
  op_ = op;
  own_adaptation_ = operators::operator_info(op.name).time_dependent;
  sampler_ = std::make_unique<sampling::Sampler>(op.sampling);
  width_ = height_ = 0;
  curve_ready_ = false;
  // Samples of the old configuration still on their way are dropped.
  for (Slot& slot : slots_ring_) {
    if (slot.fence) gl_.DeleteSync(slot.fence);
    slot.fence = nullptr;
  }
}

void SampledOperatorStage::upload_rects(const sampling::Sampler::Plan& plan) {
  const int rows = rows_for(plan.slots);
  if (plan.slots != slots_ || !samples_.texture) {
    release(gl_, samples_);
    gl_.DeleteTextures(1, &rect_texture_);
    samples_ = make_target(gl_, kRowSlots, rows, GL_R32F, GL_RED, GL_FLOAT);
    rect_texture_ = make_texture(gl_, kRowSlots, rows, GL_RGBA32I, GL_RGBA_INTEGER, GL_INT);
    rects_.assign(static_cast<size_t>(kRowSlots) * rows * 4, 0);
    slots_ = plan.slots;
    for (Slot& slot : slots_ring_) {
      gl_.DeleteBuffers(1, &slot.buffer);
      slot.buffer = 0;
    }
  }
  for (size_t k = 0; k < plan.rects.size(); ++k) {
    const sampling::SampleRect& r = plan.rects[k];
    GLint* texel = &rects_[4 * ((plan.first + k) % plan.slots)];
    texel[0] = r.x0;
    texel[1] = r.y0;
    texel[2] = r.x1;
    texel[3] = r.y1;
  }
  // The rows the plan touched (a range that wraps touches all: a reset's plan does anyway).
  const size_t first = plan.first, last = plan.first + plan.rects.size() - 1;
  const bool wraps = last >= plan.slots;
  const int row0 = wraps ? 0 : static_cast<int>(first / kRowSlots);
  const int row1 = wraps ? rows - 1 : static_cast<int>(last / kRowSlots);
  gl_.BindTexture(GL_TEXTURE_2D, rect_texture_);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  gl_.TexSubImage2D(GL_TEXTURE_2D, 0, 0, row0, kRowSlots, row1 - row0 + 1, GL_RGBA_INTEGER, GL_INT,
                    &rects_[static_cast<size_t>(row0) * kRowSlots * 4]);
}

void SampledOperatorStage::gather(const FrameInput& frame, const Target& state,
                                  const Target& statistics, double dt, bool reset) {
  passes_.timer.begin(kName);
  const bool resized = frame.width != width_ || frame.height != height_;
  width_ = frame.width;
  height_ = frame.height;
  const sampling::Sampler::Plan& plan = sampler_->plan(frame.width, frame.height, reset || resized);
  if (plan.slots == 0) return;
  upload_rects(plan);

  // A slot still on its way is read first: the operator sees every frame.
  Slot& slot = slots_ring_[next_];
  if (slot.fence) collect(true);
  next_ = 1 - next_;

  const GLuint program = programs_.get(input_defines(frame));
  passes_.use(program);
  passes_.set_input_uniforms(program, frame);
  passes_.bind_texture(0, frame.texture);
  passes_.bind_texture(1, rect_texture_);
  gl_.Uniform1i(passes_.uniform(program, "u_input"), 0);
  gl_.Uniform1i(passes_.uniform(program, "u_rects"), 1);
  gl_.Uniform1i(passes_.uniform(program, "u_row"), kRowSlots);
  gl_.Uniform1i(passes_.uniform(program, "u_slots"), static_cast<GLint>(plan.slots));
  gl_.Uniform1i(passes_.uniform(program, "u_first"), static_cast<GLint>(plan.first));
  gl_.Uniform1i(passes_.uniform(program, "u_count"), static_cast<GLint>(plan.rects.size()));
  gl_.Uniform1f(passes_.uniform(program, "u_largest_finite"), FLT_MAX);
  passes_.draw_into(samples_);

  // ES reads float targets back as RGBA only.
  const size_t sample_bytes = (passes_.gles ? 4 : 1) * sizeof(float);
  const GLsizeiptr bytes = static_cast<GLsizeiptr>(kHeaderFloats * sizeof(float) +
                                                   sample_bytes * kRowSlots * samples_.height);
  bind_pack_buffer(gl_, slot.buffer, bytes);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 4);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, state.framebuffer);
  gl_.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, nullptr);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, statistics.framebuffer);
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl_.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, reinterpret_cast<void*>(4 * sizeof(float)));
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT2);
  gl_.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, reinterpret_cast<void*>(8 * sizeof(float)));
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, samples_.framebuffer);
  gl_.ReadPixels(0, 0, kRowSlots, samples_.height, passes_.gles ? GL_RGBA : GL_RED, GL_FLOAT,
                 reinterpret_cast<void*>(kHeaderFloats * sizeof(float)));
  gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  slot.fence = gl_.FenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  slot.dt = dt;
  slot.reset = reset || resized;
  slot.samples = plan.slots;
  slot.order = ++queued_;
}

void SampledOperatorStage::collect(bool wait) {
  // Oldest first: a time-dependent operator advances frame by frame.
  Slot* order[2] = {&slots_ring_[0], &slots_ring_[1]};
  if (order[0]->order > order[1]->order) std::swap(order[0], order[1]);
  for (Slot* slot : order) {
    if (!slot->fence) continue;
    const GLenum status = gl_.ClientWaitSync(slot->fence, wait ? GL_SYNC_FLUSH_COMMANDS_BIT : 0,
                                             wait ? GL_TIMEOUT_IGNORED : 0);
    if (status != GL_ALREADY_SIGNALED && status != GL_CONDITION_SATISFIED) return;
    gl_.DeleteSync(slot->fence);
    slot->fence = nullptr;
    gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, slot->buffer);
    const size_t stride = passes_.gles ? 4 : 1;
    const GLsizeiptr bytes =
        static_cast<GLsizeiptr>((kHeaderFloats + stride * slot->samples) * sizeof(float));
    const void* mapped = gl_.MapBufferRange(GL_PIXEL_PACK_BUFFER, 0, bytes, GL_MAP_READ_BIT);
    if (mapped) {
      arrive(*slot, mapped);
      gl_.UnmapBuffer(GL_PIXEL_PACK_BUFFER);
    }
    gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  }
}

// The operator on one frame's samples and statistics, in world luminance (x input_scale).
void SampledOperatorStage::arrive(const Slot& slot, const void* mapped) {
  const float* f = static_cast<const float*>(mapped);
  const double s = op_.input_scale;
  const size_t stride = passes_.gles ? 4 : 1;
  values_.resize(slot.samples);
  double sample_sum = 0;
  for (size_t i = 0; i < slot.samples; ++i) {
    values_[i] = s * static_cast<double>(f[kHeaderFloats + stride * i]);
    sample_sum += values_[i];
  }
  const double pixels = static_cast<double>(width_) * height_;
  operators::FrameStatistics stats;
  stats.luminance = values_;
  stats.log_average = s * std::exp(static_cast<double>(own_adaptation_ ? f[3] : f[0]));
  stats.max = s * static_cast<double>(f[6]);
  stats.min = s * static_cast<double>(f[5]);
  stats.min_positive = f[9] < FLT_MAX ? s * static_cast<double>(f[9]) : 0.0;
  stats.mean = pixels > 0 && std::isfinite(f[8]) ? s * static_cast<double>(f[8]) / pixels
                                                 : sample_sum / std::max<size_t>(1, slot.samples);
  operator_->prepare(stats, slot.dt, slot.reset);
  curve_ = fit_sorted_operator_curve(*operator_, sorted_.update(values_), stats.min_positive,
                                     stats.max, op_.segments);
  set_table();
  curve_ready_ = true;
}

void SampledOperatorStage::set_table() {
  const double log_scale_input = std::log(op_.input_scale);
  lookup_.at_zero = static_cast<float>(curve_.display_at_zero);
  if (curve_.log_luminance.empty()) {
    // No lit sample: every pixel takes the operator's value at 0.
    lookup_.log_first = std::log(FLT_MAX);
    lookup_.log_scale = 1;
    lookup_.first_world = FLT_MAX;
    lookup_.first_display = lookup_.last_display = lookup_.at_zero;
    return;
  }
  const double x0 = curve_.log_luminance.front(), x1 = curve_.log_luminance.back();
  lookup_.log_first = static_cast<float>(x0 - log_scale_input);
  lookup_.log_scale = x1 > x0 ? static_cast<float>((kTableSize - 1) / (x1 - x0)) : FLT_MAX;
  lookup_.first_world = static_cast<float>(std::exp(x0 - log_scale_input));
  lookup_.first_display = static_cast<float>(curve_.display.front());
  lookup_.last_display = static_cast<float>(curve_.display.back());
  const std::vector<double> table = curve_.uniform_table(kTableSize);
  // Texel i: points i and i + 1, what a pixel between them interpolates.
  std::vector<float> texels(2 * table.size());
  for (size_t i = 0; i < table.size(); ++i) {
    texels[2 * i] = static_cast<float>(table[i]);
    texels[2 * i + 1] = static_cast<float>(table[std::min(i + 1, table.size() - 1)]);
  }
  gl_.BindTexture(GL_TEXTURE_2D, lookup_.table);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  gl_.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kTableSide, kTableSide, GL_RG, GL_FLOAT, texels.data());
}

}  // namespace tonemap::gpu
