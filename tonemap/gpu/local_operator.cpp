#include "gpu/local_operator.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "gpu/program.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::gpu {

LocalOperatorStage::LocalOperatorStage(Passes& passes)
    : passes_(passes), gl_(passes.gl), gaussian_(passes), packed_(passes) {}

LocalOperatorStage::~LocalOperatorStage() {
  if (gl_.DeleteProgram) release_all();
}

void LocalOperatorStage::release_all() {
  for (Target* t : {&scaled_, &blurred_[0], &blurred_[1], &selection_}) release(gl_, *t);
  gl_.DeleteRenderbuffers(1, &stencil_);
  stencil_ = 0;
  for (GLuint* p : {&scale_[0], &scale_[1], &scale_[2], &scale_[3], &select_}) {
    gl_.DeleteProgram(*p);
    *p = 0;
  }
  gaussian_.configure(0, 0, 0, BlurMethod::Exact, 0);
  packed_.configure(0, 0, 0, 0);
  storage_ = 0;
  multiscale_ = false;
}

void LocalOperatorStage::configure(int width, int height, const ToneMapParams& params,
                                   Precision precision, BlurMethod blur) {
  params_ = params;
  precision_ = precision;
  const GLenum storage = params.zones == 0 ? 0 : precision == Precision::Fp16 ? GL_R16F : GL_R32F;
  const bool multiscale = blur == BlurMethod::Multiscale;
  if (storage != storage_ || width != scaled_.width || height != scaled_.height ||
      multiscale != multiscale_) {
    release_all();
    if (!storage) return;
    scaled_ = make_target(gl_, width, height, storage, GL_RED, GL_FLOAT);
    // The multiscale blurs keep their own levels and the display pass selects V_m: no V
    // buffers, selection or stencil at full resolution.
    if (!multiscale) allocate_selection(width, height, storage);
    storage_ = storage;
    multiscale_ = multiscale;
  }
  blur_ = blur;
  if (multiscale) {
    gaussian_.configure(0, 0, 0, BlurMethod::Exact, 0);
    packed_.configure(width, height, storage, params.zones);
  } else {
    packed_.configure(0, 0, 0, 0);
    gaussian_.configure(width, height, storage, blur, params.zones);
  }
}

void LocalOperatorStage::allocate_selection(int width, int height, GLenum storage) {
  select_ = build_program(gl_, version_header(passes_.gles), "local_operator.frag");
  for (Target* t : {&blurred_[0], &blurred_[1]})
    *t = make_target(gl_, width, height, storage, GL_RED, GL_FLOAT);
  selection_ =
      make_target(gl_, width, height, storage == GL_R16F ? GL_RG16F : GL_RG32F, GL_RG, GL_FLOAT);
  gl_.GenRenderbuffers(1, &stencil_);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, stencil_);
  gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, 0);
  for (Target* t : {&blurred_[0], &blurred_[1], &selection_}) {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, t->framebuffer);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                stencil_);
    try {
      check_complete(gl_, "the local operator's stencil buffer");
    } catch (...) {
      release_all();
      throw;
    }
  }
}

void LocalOperatorStage::choose_blur_path() {
  if (multiscale_) return;  // no fragment-or-compute choice there
  // The largest blur at full resolution, with the selection step that reads it.
  int zone = params_.zones - 1;
  while (zone > 0 && blur_ == BlurMethod::Pyramid && pyramid_level(zone) > 0) --zone;
  current_ = 0;
  gaussian_.choose_path(zone, scaled_, blurred_[1], [&] { select(zone, false); });
}

// Pixels still open (stencil 0) with |activity| > epsilon take V_i and are closed; the last
// step gives every open pixel V_i.
void LocalOperatorStage::select(int zone, bool last) {
  passes_.timer.begin(kName);
  const GLuint p = select_;
  passes_.use(p);
  passes_.bind_texture(1, blurred_[current_].texture);
  passes_.bind_texture(2, blurred_[1 - current_].texture);
  gl_.Uniform1i(passes_.uniform(p, "u_current"), 1);
  gl_.Uniform1i(passes_.uniform(p, "u_next"), 2);
  const double s = zone_scale(zone);
  gl_.Uniform1f(passes_.uniform(p, "u_sharpening"),
                static_cast<float>(std::exp2(params_.phi) * params_.key / (s * s)));
  gl_.Uniform1f(passes_.uniform(p, "u_epsilon"), static_cast<float>(params_.epsilon));
  gl_.Uniform1i(passes_.uniform(p, "u_last"), last);
  gl_.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  passes_.draw_into(selection_);
  gl_.StencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
}

// L = key / L̄w * Lw into the storage precision.
void LocalOperatorStage::scale(const FrameInput& input, const Target& state) {
  passes_.timer.begin(kName);
  GLuint& p = scale_[input.srgb + 2 * input.expansion.has_value()];
  if (!p) {
    p = build_program(gl_,
                      version_header(passes_.gles) + input_defines(input) +
                          "#define ROUND_TO_HALF " + std::to_string(storage_ == GL_R16F) + "\n",
                      "local_operator_scale.frag");
  }
  passes_.use(p);
  passes_.set_input_uniforms(p, input);
  passes_.bind_texture(0, input.texture);
  passes_.bind_texture(1, state.texture);
  gl_.Uniform1i(passes_.uniform(p, "u_input"), 0);
  gl_.Uniform1i(passes_.uniform(p, "u_state"), 1);
  gl_.Uniform1f(passes_.uniform(p, "u_key"), static_cast<float>(params_.key));
  gl_.Uniform1f(passes_.uniform(p, "u_max_lift"),
                static_cast<float>(std::min(params_.max_lift, double{FLT_MAX})));
  gl_.Uniform1f(passes_.uniform(p, "u_largest_finite"), FLT_MAX);
  gl_.Uniform1f(passes_.uniform(p, "u_storage_max"), storage_max());
  passes_.draw_into(scaled_);
}

void LocalOperatorStage::run(const FrameInput& input, const Target& state,
                             SettledBlocksStage* settled, GLuint settled_query) {
  const int zones = params_.zones;
  const bool adaptive = settled != nullptr;
  if (multiscale_) {
    // Every scale, once: where every block is settled (zones = auto) nothing runs.
    stepwise_ = false;
    if (adaptive) passes_.begin_region(settled_query);
    scale(input, state);
    packed_.run(scaled_);
    passes_.end_region();
    return;
  }
  const GLint zero_stencil = 0;
  gl_.Enable(GL_STENCIL_TEST);
  gl_.StencilMask(0xff);
  gl_.StencilFunc(GL_EQUAL, 0, 0xff);
  gl_.StencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  if (adaptive) passes_.begin_region(settled_query);
  const bool needed_all = last_zones_run_ == zones && frames_since_probe_ < kProbeFrames;
  stepwise_ = adaptive && passes_.conditional && last_zones_run_ != 0 && !needed_all;
  // A frame after one that needed every scale (a photograph) runs them all unless every
  // block settles: there the compute blurs may serve; elsewhere scales are skipped.
  gaussian_.allow_compute(
      !(adaptive && passes_.conditional && (stepwise_ || last_zones_run_ != zones)));
  frames_since_probe_ = stepwise_ ? 0 : std::min(frames_since_probe_ + 1, kProbeFrames);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, selection_.framebuffer);
  gl_.ClearBufferiv(GL_STENCIL, 0, &zero_stencil);
  if (adaptive) settled->mark_settled(selection_);

  scale(input, state);

  gaussian_.start_frame();
  current_ = 0;
  gaussian_.blur(0, scaled_, blurred_[current_]);
  for (int i = 0; i + 1 < zones; ++i) {
    if (stepwise_ && i > 0) passes_.begin_region(settled->count_open(selection_));
    gaussian_.blur(i + 1, scaled_, blurred_[1 - current_]);
    select(i, false);
    current_ = 1 - current_;
  }
  if (stepwise_ && zones > 1) passes_.begin_region(settled->count_open(selection_));
  select(zones - 1, true);
  passes_.end_region();
  gl_.Disable(GL_STENCIL_TEST);
}

const Target& LocalOperatorStage::largest_convolution() {
  gaussian_.start_frame();
  gaussian_.blur(params_.zones - 1, scaled_, blurred_[current_]);
  return blurred_[current_];
}

}  // namespace tonemap::gpu
