// The GPU pipeline: the reference's stages as GLSL passes, in any current GL >= 3.3 or
// GLES >= 3.0 context, with entry points from its own loader instance (never globals), so the
// same code can later run inside the interposer on the real, un-interposed functions.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "tonemap/adaptation.hpp"
#include "tonemap/curve.hpp"
#include "tonemap/expand.hpp"
#include "tonemap/gamma_ramp.hpp"
#include "tonemap/operators.hpp"
#include "tonemap/params.hpp"
#include "tonemap/raster.hpp"
#include "tonemap/reference.hpp"
#include "tonemap/sampling.hpp"

namespace tonemap::gpu {

class GpuError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What eglGetProcAddress, glXGetProcAddress and OSMesaGetProcAddress have in common.
using ProcAddress = void (*)();
using ProcLoader = ProcAddress (*)(const char* name);

enum class GlApi { OpenGL, OpenGLES };

// How a headless context is made: EGL surfaceless (Mesa, GL or GLES) or OSMesa (GL only).
enum class HeadlessBackend { Egl, OSMesa };

// A context without a window, for tools and tests.
class HeadlessContext {
 public:
  // Creates and makes current a GL 3.3 core or GLES 3.0 (or newer) context; throws GpuError.
  static std::unique_ptr<HeadlessContext> create(GlApi api = GlApi::OpenGL,
                                                 HeadlessBackend backend = HeadlessBackend::Egl);
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  void make_current();
  ProcLoader loader() const;
  GlApi api() const { return api_; }

 private:
  HeadlessContext() = default;
  static std::unique_ptr<HeadlessContext> create_osmesa();

  GlApi api_ = GlApi::OpenGL;
  HeadlessBackend backend_ = HeadlessBackend::Egl;
  void* display_ = nullptr;
  void* context_ = nullptr;
  unsigned char osmesa_buffer_[4] = {};  // OSMesa needs a colour buffer to make current
};

// What the last frame measured, read back from the GPU.
struct FrameStatistics {
  double log_average = 0;    // this frame's Eq. 1
  double key_luminance = 0;  // the adapted L̄w used in Eq. 2
  double max_luminance = 0;  // this frame's largest Lw
  double min_luminance = 0;
  SanitizeCounts sanitized;  // R, G and B samples sanitising replaced, as the reference counts
  // The local operator's work: scales computed (zones = auto: 0 when every block is settled,
  // fewer than the maximum once no pixel is without its zone), and the GL passes the frame ran.
  int zones_run = 0;
  int passes = 0;
  // zones = auto: 8x8 blocks in the frame, and those some scale could still change (-1 where
  // only boolean occlusion queries exist, OpenGL ES).
  long long blocks = 0;
  long long unsettled_blocks = 0;
};

// What the last pass writes: linear values, or sRGB-encoded 8-bit values (optionally
// dithered, as the reference's encode_srgb8).
enum class Encoding { Linear, Srgb, SrgbDither };

// Storage of the local operator's intermediate buffers (scaled luminance, blurs, V_m). The
// reduction chain and the adaptation state are always fp32: they hold sums over millions of
// pixels and a state integrated over thousands of frames.
enum class Precision { Fp16, Fp32 };

// How the local operator's Gaussians are computed: `Exact` with the reference's weights at full
// resolution, a pass pair per scale; `Pyramid` the same but at 2^k times lower resolution for
// scales whose sigma is at least 3 px (box-downsampled, blurred with the remaining variance,
// bilinearly upsampled); `Multiscale` every scale in three pass pairs, four scales to a pass,
// zones 0-3 at full resolution, 4-5 at half and 6-7 at a quarter, V_m selected in the display
// pass (gpu/gaussian_packed.cpp; docs/gpu.md, "The multiscale blur").
enum class BlurMethod { Exact, Pyramid, Multiscale };
// "exact", "pyramid", "multiscale" (the parameter table's words) and back; throws
// std::invalid_argument for another word.
BlurMethod blur_method_named(const std::string& name);
const char* blur_method_name(BlurMethod method);
// HDRSHIM_STATISTICS's words ("all", "1", "4": pixels of each 8x8 block) as
// Pipeline::set_statistics_sampling's pixels a side (0, 1, 2); throws std::invalid_argument for
// another word.
int statistics_sampling_named(const std::string& word);

// Intermediate results that tests compare stage by stage with the reference: the local
// operator's L, its largest blur V_{Z-1} and V_m; and for either operator the frame's
// luminance Lw and its display luminance Ld (before colour recovery).
enum class Stage {
  ScaledLuminance,
  LargestConvolution,
  LocalLuminance,
  WorldLuminance,
  DisplayLuminance
};

// A global operator of tonemap/operators.hpp through the sampled path of Artusi et al. 2003
// (docs/operators.md): each frame N samples of its luminance are gathered on the GPU and read
// back a frame late without a stall; the operator runs on them on the CPU, in double
// precision; its curve, fitted piecewise linearly in log luminance, reaches the display pass
// as a small texture, which applies it at every pixel with the usual colour recovery and
// encoding. The CPU twin is tonemap::OperatorFrames.
struct SampledOperator {
  std::string name;  // an operator of operators::operator_list(); "": Reinhard's as before
  operators::OperatorValues values;   // its parameters; a missing one takes its default
  sampling::SamplingParams sampling;  // Halton, Downsample or Random (not Exact)
  int segments = 32;                  // of the fitted curve, 1..kMaxSegments
  // The world luminance of the frame's value 1, for the operators that read absolute
  // luminance (HDRSHIM_INPUT_SCALE): the samples and the statistics are scaled by it.
  double input_scale = 1.0;
  // Throws ParameterError naming the option and the value (nothing for an empty name).
  void validate() const;
  // The operator `name` ("" and "reinhard" alike: Reinhard's operator, an empty name) with
  // its own values of `all` (values given for any operator, by key); the shim, the C API and
  // hdrtm all build it here. Throws ParameterError for no such operator.
  static SampledOperator named(const std::string& name, const operators::OperatorValues& all,
                               const sampling::SamplingParams& sampling, int segments,
                               double input_scale = 1.0);
};

class Pipeline {
 public:
  // Builds the passes in the current context; throws GpuError when the context lacks what
  // they need (version, float render targets) or a shader fails.
  static std::unique_ptr<Pipeline> create(ProcLoader loader);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Validates (std::invalid_argument) and keeps the parameters for the next frames. The local
  // operator's buffers exist only while zones > 0.
  void set_parameters(const ToneMapParams& params, const AdaptationParams& adaptation = {},
                      Precision precision = Precision::Fp16, BlurMethod blur = BlurMethod::Exact);

  // From the next frame, `op` instead of Reinhard's operator (set_parameters' key and white
  // are reinhard02's; its zones do not apply, its saturation and delta do); an empty name
  // goes back to Reinhard's. Validates first (ParameterError, and nothing changes).
  // process_linear and process_srgb8 apply the curve of the frame's own samples (they wait
  // for them); process_texture the curve of the newest samples that have arrived without a
  // stall, usually the frame before's (the first frame, or one after a reset or a new size,
  // waits for its own).
  void set_operator(const SampledOperator& op);
  // The curve the last frame applied; empty before any frame through an operator.
  ToneCurve last_curve() const;

  // After a frame with zones > 0: L, V_{Z-1} (recomputed at every pixel: the frame computes
  // it only where a pixel still needs it) or V_m of that frame, read back. zones = auto: a
  // frame whose blocks were all settled computes no L (the previous frame's is read), and
  // V_m holds 0 at settled pixels (their V is L). After any process_linear or process_srgb8
  // frame: Lw or Ld (the display pass again, on that frame).
  Plane read_stage(Stage stage);

  // zones = auto skips scales on the GPU itself (conditional rendering: OpenGL 3.3, or ES
  // with NV_conditional_render); without, it computes every scale and only the selection
  // leaves out settled pixels.
  bool conditional_rendering() const;

  // One frame: uploads `image`, advances the adaptation by dt (the first frame, or `reset`,
  // adopts the frame's log-average), tone-maps and reads the result back, as linear floats
  // or as 8-bit sRGB (optionally dithered, as the reference's encode_srgb8).
  ImageD process_linear(const Image& image, double dt, bool reset);
  Image8 process_srgb8(const Image& image, double dt, bool reset, bool dither = false,
                       unsigned seed = 0);

  // One frame entirely on the GPU: reads `texture` (a 2D RGBA float texture of width x
  // height in the current context) and writes the tone-mapped result into `framebuffer`
  // (0 for the default one) at (0, 0, width, height). The caller's GL state is restored.
  // Never calls glGetError, so errors the caller has pending stay theirs.
  void process_texture(unsigned texture, int width, int height, double dt, bool reset,
                       unsigned framebuffer, Encoding encoding = Encoding::Linear,
                       unsigned seed = 0);

  // The pixels `process_texture` reads hold sRGB-encoded display values rather than linear
  // radiance: they are decoded first (the sRGB curve, extended past 1).
  void set_input_encoding(bool srgb);

  // A gamma ramp the program set for its screen: from the next frame every pass reads the
  // frame through it first, in its encoding (tonemap::apply_gamma_ramp, one pass more). An
  // empty or identity ramp: none, and no pass.
  void set_gamma_ramp(const GammaRamp& ramp);

  // From the next frame, the frame (after the gamma ramp) is taken as 8-bit display values in
  // the input encoding and expanded into radiance (tonemap::expand) by every pass as it reads
  // the frame, with no pass of its own; nullopt: none. The parameters are the caller's to check
  // (the table's bounds).
  void set_expansion(const std::optional<Expansion>& expansion);

  // After process_linear / process_srgb8: this frame's statistics. After process_texture: the
  // newest that have reached the CPU without a stall (pixel-pack buffers and fences), usually
  // those of the frame before.
  FrameStatistics last_statistics() const;

  // The frame's statistics (the log-average, and what last_statistics() reports) from
  // samples x samples pixels of every 8x8 block (1 or 2) instead of all 64 (0, the default):
  // a jittered stratified sample that moves from frame to frame, whose error the adaptation
  // smooths over frames (docs/gpu.md, "Sampled statistics"). Frames that need every pixel
  // read every pixel still: burn-out to the largest luminance (white = max) and zones = auto.
  // Throws std::invalid_argument for other counts.
  void set_statistics_sampling(int samples);
  // Whether the last frame's statistics came from samples.
  bool statistics_sampled() const;

  // Passes with a compute-shader twin, for contexts that have them (OpenGL 4.3, OpenGL ES
  // 3.1): the log-average stage's first pass (one per input pixel, the frame's heaviest) and
  // the gaussian stage's blurs (shared-memory runs instead of 2r + 1 fetches a pixel).
  // `Auto` (the default) times both once for each frame size, with GL timer queries, and
  // keeps the faster; the others force one (to measure them). Both twins give the same
  // results as their fragment passes. Returns false for Compute without compute shaders (the
  // fragment path stays); the blur's twin also needs fp32 storage in ES (no r16f images).
  // zones = auto runs it only on frames that run every scale (after a frame that needed
  // them all): conditional rendering, which leaves out the scales a frame does not need,
  // does not apply to compute dispatches.
  enum class ComputePath { Auto, Fragment, Compute };
  bool set_log_average_path(ComputePath path);
  bool set_gaussian_path(ComputePath path);
  // Whether the last frame's first log-average pass ran as a compute shader.
  bool compute_log_average() const;
  // Whether the last frame's blurs (the gaussian stage) ran as compute shaders.
  bool compute_gaussian() const;

  // Forgets the GL objects without deleting them, for when the context that holds them is
  // gone or about to go (its destruction frees them): the destructor then makes no GL call.
  void abandon();

  // Time per stage by the wall clock, each stage bounded by a glFinish before and after (so
  // that a deferred renderer such as llvmpipe is measured doing the work; its GL_TIME_ELAPSED
  // queries under-report a full-screen pass 10-20 times). While on, every stage waits for the
  // GPU: for benchmarks, not for interactive use. `per_stage` false times the whole frame as
  // one interval instead (stage "frame"). Returns `enabled`.
  bool set_timing(bool enabled, bool per_stage = true);
  // Milliseconds per stage of the last frame, by the stages' names ("log_average",
  // "adaptation", "settled_blocks", "local_operator", "gaussian", "display"; docs/
  // architecture.md), stages that ran only.
  std::map<std::string, double> last_stage_ms() const;

  struct Impl;

 private:
  explicit Pipeline(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace tonemap::gpu
