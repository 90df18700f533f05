// The pass sequence of one frame (docs/architecture.md): log-average, adaptation, settled
// blocks (zones = auto), local operator (with the gaussian stage), display; and what the
// public interface does around it (uploads, read-backs, timing). The stages own their
// programs and buffers (one file each); this file only sizes and sequences them.
#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <utility>
#include <vector>

#include "gpu/adaptation.hpp"
#include "gpu/display.hpp"
#include "gpu/gamma_ramp.hpp"
#include "gpu/gl_loader.hpp"
#include "gpu/hex_code.hpp"
#include "gpu/local_operator.hpp"
#include "gpu/log_average.hpp"
#include "gpu/passes.hpp"
#include "gpu/program.hpp"
#include "gpu/sampled_operator.hpp"
#include "gpu/settled_blocks.hpp"
#include "gpu/state_guard.hpp"
#include "gpu/statistics_readback.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

static_assert(static_cast<int>(Encoding::SrgbDither) ==
                  static_cast<int>(DisplayStage::Output::SrgbDither),
              "process_texture passes its encoding to the display pass as it is");

BlurMethod blur_method_named(const std::string& name) {
  if (name == "exact") return BlurMethod::Exact;
  if (name == "pyramid") return BlurMethod::Pyramid;
  if (name == "multiscale") return BlurMethod::Multiscale;
  throw std::invalid_argument("blur: expected exact, pyramid or multiscale, got '" + name + "'");
}

int statistics_sampling_named(const std::string& word) {
  if (word == "all") return 0;
  if (word == "1") return 1;
  if (word == "4") return 2;
  throw std::invalid_argument("statistics: expected all, 1 or 4, got '" + word + "'");
}

const char* blur_method_name(BlurMethod method) {
  switch (method) {
    case BlurMethod::Exact:
      return "exact";
    case BlurMethod::Pyramid:
      return "pyramid";
    case BlurMethod::Multiscale:
      break;
  }
  return "multiscale";
}

struct Pipeline::Impl {
  // Declared first, destroyed last: the stages free their objects through it (and make no
  // GL call once abandon() has emptied it).
  GladGLContext gl{};
  bool gles;
  std::optional<Passes> passes;
  std::optional<LogAverageStage> log_average;
  std::optional<AdaptationStage> adaptation;
  std::optional<SettledBlocksStage> settled_blocks;
  std::optional<LocalOperatorStage> local_operator;
  std::optional<DisplayStage> display;
  std::optional<StatisticsReadback> readback;
  std::optional<GammaRampStage> gamma_ramp;  // made when a program first sets a ramp
  bool ramp_active = false;
  std::optional<Expansion> expansion;
  std::optional<SampledOperatorStage> sampled;  // made when an operator is first set
  SampledOperator op;                           // name "": Reinhard's operators
  bool op_changed = false;                      // configure `sampled` before the next frame

  ToneMapParams params;
  AdaptationParams adaptation_params;
  Precision precision = Precision::Fp16;
  BlurMethod blur = BlurMethod::Exact;
  bool input_srgb = false;

  GLuint input = 0;  // ours, for images uploaded from the CPU
  int uploaded_width = 0, uploaded_height = 0;
  bool last_frame_uploaded = false;  // the newest frame read `input` (not a caller's texture)
  Target output;                     // ours, for process_linear / process_srgb8
  GLenum output_format = 0;

  explicit Impl(ProcLoader loader) : gles(load_gl(gl, loader)) {
    passes.emplace(gl, gles);
    log_average.emplace(*passes);
    adaptation.emplace(*passes);
    settled_blocks.emplace(*passes);
    local_operator.emplace(*passes);
    display.emplace(*passes);
    readback.emplace(*passes);
  }

  ~Impl() {
    if (!gl.DeleteProgram) return;
    release(gl, output);
    gl.DeleteTextures(1, &input);
  }

  // Sizes every stage for a width x height frame; nothing is reallocated while size, zones,
  // precision and blur stay the same.
  bool sampled_operator() const { return !op.name.empty(); }
  // The zones a frame runs: none through a sampled operator.
  ToneMapParams frame_params() const {
    ToneMapParams p = params;
    if (sampled_operator()) p.zones = 0;
    return p;
  }

  void prepare(int width, int height) {
    if (output.texture && (output.width != width || output.height != height)) release(gl, output);
    log_average->resize(width, height);
    const ToneMapParams frame = frame_params();
    local_operator->configure(width, height, frame, precision, blur);
    const bool automatic = frame.zones > 0 && frame.auto_zones;
    if (!automatic && settled_blocks->configured()) readback->release_queries();
    settled_blocks->configure(automatic ? log_average->blocks().width : 0,
                              automatic ? log_average->blocks().height : 0);
    log_average->set_steps(automatic);
    log_average->set_moments(sampled_operator());
    if (sampled_operator() && op_changed) {
      if (!sampled) sampled.emplace(*passes);
      sampled->configure(op, params);
      op_changed = false;
    }
  }

  // Our own output target, for the process_* calls that read the frame back.
  const Target& output_target(int width, int height, GLenum format) {
    if (!output.texture || output_format != format) {
      release(gl, output);
      output = format == GL_RGBA32F
                   ? make_float_target(gl, width, height)
                   : make_target(gl, width, height, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE);
      output_format = format;
    }
    return output;
  }

  FrameInput upload(const Image& image) {
    std::vector<float> rgba(image.pixels() * 4);
    for (size_t i = 0; i < image.pixels(); ++i) {
      std::memcpy(&rgba[4 * i], image.pixel(i), 3 * sizeof(float));
      rgba[4 * i + 3] = image.has_alpha() ? image.pixel(i)[3] : 1.0f;
    }
    if (image.width != uploaded_width || image.height != uploaded_height) {
      gl.DeleteTextures(1, &input);
      input = make_texture(gl, image.width, image.height, GL_RGBA32F, GL_RGBA, GL_FLOAT);
      uploaded_width = image.width;
      uploaded_height = image.height;
    }
    gl.BindTexture(GL_TEXTURE_2D, input);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGBA, GL_FLOAT,
                     rgba.data());
    return {input, image.width, image.height, input_srgb, std::nullopt};
  }

  // The local operator's results for the display pass, where it ran.
  DisplayStage::Local local_results() const {
    return {local_operator->selection().texture, local_operator->packed(),
            params.auto_zones ? settled_blocks->unsettled() : 0, local_operator->storage_max()};
  }

  // One frame into `destination`.
  // `wait`: the frame's own samples are waited for (the caller reads the frame back anyway).
  void run(const FrameInput& program_frame, double dt, bool reset, DisplayStage::Output output_kind,
           unsigned seed, const Target& destination, bool wait) {
    Passes& p = *passes;
    p.start_frame(readback->start_frame());
    const ToneMapParams params = frame_params();
    const bool local = params.zones > 0;
    // Auto paths are timed before the frame's own passes and queries.
    log_average->choose_path(program_frame, static_cast<float>(params.delta));
    if (local) local_operator->choose_blur_path();
    p.forget_passes();
    if (!p.timer.per_stage()) p.timer.begin("frame");
    // Where the program set a gamma ramp, every pass reads its frame through it.
    FrameInput frame = ramp_active ? gamma_ramp->apply(program_frame, precision) : program_frame;
    // An 8-bit program's display values: every pass expands them as it reads them.
    frame.expansion = expansion;

    // Burn-out to the frame's largest luminance needs every pixel's.
    // So do the sampled operators, for the frame's mean and its darkest non-black pixel.
    const bool exact =
        (params.zones == 0 && params.white.mode == White::Mode::Max) || sampled_operator();
    log_average->run(frame, static_cast<float>(params.delta), exact);
    adaptation->run(log_average->result(), log_average->pixels(), dt, reset, adaptation_params);
    const Target& state = adaptation->state();
    const CurveTable* curve = nullptr;
    if (sampled_operator()) {
      sampled->gather(frame, state, log_average->result(), dt, reset);
      sampled->collect(wait || !sampled->ready());
      curve = &sampled->lookup();
    }

    GLuint settled_query = 0;
    if (local) {
      if (params.auto_zones) settled_query = settled_blocks->run(*log_average, state);
      local_operator->note_zones_run(readback->zones_run());
      local_operator->run(frame, state, params.auto_zones ? &*settled_blocks : nullptr,
                          settled_query);
    }

    // zones = auto: the global operator when every block is settled (only then, with
    // inverted conditions; else always, and overwritten), the local one when some block is
    // not.
    const DisplayStage::Local results = local ? local_results() : DisplayStage::Local{};
    if (settled_query) {
      if (p.inverted) gl.BeginConditionalRender(settled_query, GL_QUERY_WAIT_INVERTED);
      display->draw(frame, state, nullptr, params, output_kind, seed, destination);
      if (p.inverted) gl.EndConditionalRender();
      p.begin_region(settled_query);
      display->draw(frame, state, &results, params, output_kind, seed, destination);
      p.end_region();
      p.drop_region();
    } else {
      display->draw(frame, state, local ? &results : nullptr, params, output_kind, seed,
                    destination, curve);
    }
    p.count_unconditional();  // one display pass a frame (two where the local overwrites)
    display->end_frame();
    log_average->end_frame();
    if (p.timer.enabled()) p.timer.collect();

    readback->queue(
        state, log_average->result(),
        {p.counts(), params.zones,
         static_cast<long long>(log_average->blocks().width) * log_average->blocks().height,
         local_operator->stepwise() && local});
  }

  Plane read_plane(const Target& t, int channel = 0) {
    std::vector<float> rgba(static_cast<size_t>(t.width) * t.height * 4);
    gl.BindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl.ReadPixels(0, 0, t.width, t.height, GL_RGBA, GL_FLOAT, rgba.data());
    Plane out(t.width, t.height, 1);
    for (size_t i = 0; i < out.pixels(); ++i) out.data[i] = rgba[4 * i + channel];
    return out;
  }

  void check_error(const char* where) {
    const GLenum e = gl.GetError();
    if (e != GL_NO_ERROR) throw GpuError("GL error " + hex_code(e) + " " + where);
  }
};

std::unique_ptr<Pipeline> Pipeline::create(ProcLoader loader) {
  // No glGetError here: the caller may have errors pending that are theirs to read. Programs
  // that do not link and incomplete targets throw. The local operator's programs are built
  // with its buffers, when a frame first needs them.
  return std::unique_ptr<Pipeline>(new Pipeline(std::make_unique<Impl>(loader)));
}

Pipeline::Pipeline(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Pipeline::~Pipeline() = default;

void Pipeline::set_parameters(const ToneMapParams& params, const AdaptationParams& adaptation,
                              Precision precision, BlurMethod blur) {
  params.validate();
  adaptation.validate();
  Impl& p = *impl_;
  // reinhard02 reads the key and the white: its curve starts again when they change.
  if (p.sampled_operator() &&
      (params.key != p.params.key || params.white.mode != p.params.white.mode ||
       params.white.value != p.params.white.value))
    p.op_changed = true;
  p.params = params;
  p.adaptation_params = adaptation;
  p.precision = precision;
  p.blur = blur;
  p.settled_blocks->set_parameters(params, blur, precision);
}

Plane Pipeline::read_stage(Stage stage) {
  Impl& p = *impl_;
  const StateGuard guard(p.gl, p.gles);
  // The multiscale blurs keep no full-resolution V_m or V_{Z-1}: the display pass selects and
  // writes them beside Ld and Lw (display.frag, OUTPUT 3).
  const bool multiscale = p.local_operator->packed() != nullptr;
  const bool from_display =
      stage == Stage::WorldLuminance || stage == Stage::DisplayLuminance ||
      (multiscale && (stage == Stage::LocalLuminance || stage == Stage::LargestConvolution));
  if (from_display) {
    if (!p.output.texture)
      throw GpuError("read_stage: no process_linear or process_srgb8 frame has run");
    // The display pass again, writing (Ld, Lw): it depends on nothing the frame changed since.
    FrameInput frame = p.ramp_active ? p.gamma_ramp->last()
                                     : FrameInput{p.input, p.uploaded_width, p.uploaded_height,
                                                  p.input_srgb, std::nullopt};
    frame.expansion = p.expansion;
    Target scratch = make_float_target(p.gl, frame.width, frame.height);
    p.passes->bind_vertex_array();
    const DisplayStage::Local results = p.local_results();
    const ToneMapParams params = p.frame_params();
    const bool local = params.zones > 0 && p.local_operator->configured();
    p.display->draw(frame, p.adaptation->state(), local ? &results : nullptr, params,
                    DisplayStage::Output::DisplayLuminance, 0, scratch,
                    p.sampled_operator() && p.sampled ? &p.sampled->lookup() : nullptr);
    const int channel = stage == Stage::WorldLuminance       ? 1
                        : stage == Stage::LocalLuminance     ? 2
                        : stage == Stage::LargestConvolution ? 3
                                                             : 0;
    Plane out = p.read_plane(scratch, channel);
    release(p.gl, scratch);
    return out;
  }
  if (!p.local_operator->configured())
    throw GpuError("read_stage: no local-operator frame has run");
  switch (stage) {
    case Stage::ScaledLuminance:
      return p.read_plane(p.local_operator->scaled());
    case Stage::LargestConvolution:
      p.passes->bind_vertex_array();
      p.passes->forget_passes();
      return p.read_plane(p.local_operator->largest_convolution());
    case Stage::LocalLuminance:
    case Stage::WorldLuminance:
    case Stage::DisplayLuminance:
      break;
  }
  return p.read_plane(p.local_operator->selection());
}

namespace {

// Reads the output target back as `image`'s size and channel count.
template <typename T>
Raster<T> read_output(Pipeline::Impl& p, const Image& image, GLenum type) {
  std::vector<T> rgba(image.pixels() * 4);
  p.gl.BindFramebuffer(GL_FRAMEBUFFER, p.output.framebuffer);
  p.gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  p.gl.ReadPixels(0, 0, image.width, image.height, GL_RGBA, type, rgba.data());
  p.check_error("while tone-mapping");
  Raster<T> out(image.width, image.height, image.has_alpha() ? 4 : 3);
  for (size_t i = 0; i < image.pixels(); ++i) {
    for (int c = 0; c < out.channels; ++c) out.pixel(i)[c] = rgba[4 * i + c];
  }
  return out;
}

}  // namespace

ImageD Pipeline::process_linear(const Image& image, double dt, bool reset) {
  Impl& p = *impl_;
  const StateGuard guard(p.gl, p.gles);
  p.prepare(image.width, image.height);
  const FrameInput frame = p.upload(image);
  p.run(frame, dt, reset, DisplayStage::Output::Linear, 0,
        p.output_target(image.width, image.height, GL_RGBA32F), true);
  p.last_frame_uploaded = true;
  p.readback->wait();
  return convert_raster<double>(read_output<float>(p, image, GL_FLOAT));
}

Image8 Pipeline::process_srgb8(const Image& image, double dt, bool reset, bool dither,
                               unsigned seed) {
  Impl& p = *impl_;
  const StateGuard guard(p.gl, p.gles);
  p.prepare(image.width, image.height);
  const FrameInput frame = p.upload(image);
  p.run(frame, dt, reset, dither ? DisplayStage::Output::SrgbDither : DisplayStage::Output::Srgb,
        seed, p.output_target(image.width, image.height, GL_RGBA8), true);
  p.last_frame_uploaded = true;
  p.readback->wait();
  return read_output<unsigned char>(p, image, GL_UNSIGNED_BYTE);
}

void Pipeline::process_texture(unsigned texture, int width, int height, double dt, bool reset,
                               unsigned framebuffer, Encoding encoding, unsigned seed) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("process_texture: empty frame");
  Impl& p = *impl_;
  const StateGuard guard(p.gl, p.gles);
  p.prepare(width, height);
  p.readback->poll();
  p.last_frame_uploaded = false;
  p.run({texture, width, height, p.input_srgb, std::nullopt}, dt, reset,
        static_cast<DisplayStage::Output>(encoding), seed, Target{0, framebuffer, width, height},
        false);
}

FrameStatistics Pipeline::last_statistics() const {
  return impl_->readback->latest();
}

bool Pipeline::set_timing(bool enabled, bool per_stage) {
  impl_->passes->timer.enable(enabled, per_stage);
  return enabled;
}

std::map<std::string, double> Pipeline::last_stage_ms() const {
  return impl_->passes->timer.last_ms();
}

void Pipeline::set_statistics_sampling(int samples) {
  impl_->log_average->set_sampling(samples);
}

bool Pipeline::statistics_sampled() const {
  return impl_->log_average->sampled();
}

bool Pipeline::set_log_average_path(ComputePath path) {
  return impl_->log_average->set_path(path);
}

bool Pipeline::set_gaussian_path(ComputePath path) {
  return impl_->local_operator->gaussian().set_path(path);
}

bool Pipeline::compute_gaussian() const {
  return impl_->local_operator->gaussian().compute();
}

bool Pipeline::conditional_rendering() const {
  return impl_->passes->conditional;
}

bool Pipeline::compute_log_average() const {
  return impl_->log_average->compute();
}

void Pipeline::abandon() {
  impl_->gl = GladGLContext{};
}

void Pipeline::set_gamma_ramp(const GammaRamp& ramp) {
  Impl& p = *impl_;
  p.ramp_active = !ramp.empty() && !ramp.identity();
  if (!p.ramp_active) return;
  const StateGuard guard(p.gl, p.gles);
  if (!p.gamma_ramp) p.gamma_ramp.emplace(*p.passes);
  p.gamma_ramp->set_ramp(ramp);
}

void Pipeline::set_expansion(const std::optional<Expansion>& expansion) {
  impl_->expansion = expansion;
}

void Pipeline::set_operator(const SampledOperator& op) {
  Impl& p = *impl_;
  if (op.name.empty()) {
    p.op = SampledOperator{};
    return;
  }
  op.validate();
  operators::make_operator(op.name, op.values, p.params);  // its parameters, checked now
  p.op = op;
  p.op_changed = true;
}

ToneCurve Pipeline::last_curve() const {
  const Impl& p = *impl_;
  return p.sampled_operator() && p.sampled ? p.sampled->curve() : ToneCurve{};
}

void Pipeline::set_input_encoding(bool srgb) {
  impl_->input_srgb = srgb;
}

}  // namespace tonemap::gpu
