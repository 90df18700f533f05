#include <glad/gl.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <utility>
#include <vector>

#include "gpu/compute_pass.hpp"
#include "gpu/gl_loader.hpp"
#include "gpu/hex_code.hpp"
#include "gpu/program.hpp"
#include "gpu/state_guard.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::gpu {

namespace {

constexpr int kReductionBlock = 8;  // each reduction texel sums an 8x8 block
// zones = auto checks step by step at least every this many frames (see Impl::stepwise).
constexpr int kProbeFrames = 8;
// zones = auto decides per reduction block, as the reference does.
static_assert(kReductionBlock == tonemap::kSettleBlock);
// A statistics slot: the state texel, the range texel (4 floats each), the counts (4 uints).
constexpr GLsizeiptr kStatisticsBytes = 8 * sizeof(float) + 4 * sizeof(GLuint);

// The pyramid blur takes the level 2^k with k = floor(log2(sigma / kPyramidSigma)), so that at
// least kPyramidSigma low-resolution pixels of blur remain to be done there.
constexpr double kPyramidSigma = 1.5;

int pyramid_level(int zone) {
  const double sigma = tonemap::zone_scale(zone) / 4.0;
  return std::max(0, static_cast<int>(std::floor(std::log2(sigma / kPyramidSigma))));
}

// The Gaussian scale to apply at level k so that downsampling (a box of 2^k: variance
// (4^k - 1) / 12), this blur (the reference's kernel: sigma^2 + 1/12) and bilinear
// upsampling (a tent: 4^k / 6) add up to the variance of the full-resolution kernel.
double pyramid_scale(int zone, int level) {
  const double sigma = tonemap::zone_scale(zone) / 4.0;
  const double f = std::ldexp(1.0, 2 * level);  // 4^k
  const double low = (sigma * sigma + 1.0 / 12.0 - (f - 1.0) / 12.0 - f / 6.0) / f - 1.0 / 12.0;
  return 4.0 * std::sqrt(std::max(low, 0.0625));
}

// How far (pixels) the blur of `zone` reaches: the kernel's radius, or at pyramid level k
// the low-resolution radius r plus the box and the bilinear tap, within 2^k (r + 1.5).
int blur_reach(int zone, BlurMethod method) {
  const int k = method == BlurMethod::Pyramid ? pyramid_level(zone) : 0;
  if (k == 0) return tonemap::gaussian_radius(tonemap::zone_scale(zone));
  return (tonemap::gaussian_radius(pyramid_scale(zone, k)) + 2) << k;
}

// The mean L1 offset sum_u W(p, u) (|ux - px| + |uy - py|) of the blur of `zone` as computed
// here: the reference's kernel, or for the pyramid the box, the low-resolution kernel and the
// bilinear taps, followed in 1-D at every phase of p (the largest kept). zones = auto bounds
// |V - L| by it times the largest step between neighbours.
double blur_mean_offset(int zone, BlurMethod method) {
  const int k = method == BlurMethod::Pyramid ? pyramid_level(zone) : 0;
  const std::vector<double> w =
      tonemap::gaussian_kernel(k == 0 ? tonemap::zone_scale(zone) : pyramid_scale(zone, k));
  const int r = static_cast<int>(w.size() / 2);
  if (k == 0) {
    double mean = 0;
    for (int i = -r; i <= r; ++i) mean += w[i + r] * std::abs(i);
    return 2 * mean;
  }
  const int f = 1 << k;
  double most = 0;
  for (int phase = 0; phase < f; ++phase) {
    const double p = phase;  // a pixel of low-resolution texel 0, far from any edge
    const double u = (p + 0.5) / f - 0.5;
    const int i0 = static_cast<int>(std::floor(u));
    const double t = u - i0;
    double mean = 0;
    for (int tap = 0; tap < 2; ++tap) {
      const double tap_weight = tap == 0 ? 1 - t : t;
      for (int m = -r; m <= r; ++m) {
        const int texel = i0 + tap + m;  // covers full-resolution pixels texel * f .. + f - 1
        double offsets = 0;
        for (int x = texel * f; x < texel * f + f; ++x) offsets += std::abs(x - p);
        mean += tap_weight * w[m + r] * offsets / f;
      }
    }
    most = std::max(most, mean);
  }
  return 2 * most;
}

// A colour texture with its framebuffer (reduction levels: a second, integer one).
struct Target {
  GLuint texture = 0;
  GLuint framebuffer = 0;
  int width = 0;
  int height = 0;
  GLuint counts = 0;  // RGBA32UI at GL_COLOR_ATTACHMENT1
};

}  // namespace

struct Pipeline::Impl {
  GladGLContext gl{};
  bool gles = false;
  GLuint vao = 0;
  GLuint reduce_luminance = 0, reduce = 0, adaptation = 0, tone_map = 0;
  GLuint reduce_compute = 0;  // the first reduction pass as a compute shader, where there are
  Pipeline::ComputePath reduction_path = Pipeline::ComputePath::Auto;
  bool use_compute = false;
  bool reduction_measured = false;  // Auto: both paths timed for this frame size
  // The blurs' compute twin, built with the local buffers where the storage format can be an
  // image (not r16f in ES).
  bool compute_capable = false;
  GLuint gaussian_compute = 0;
  Pipeline::ComputePath blur_path = Pipeline::ComputePath::Auto;
  bool use_compute_blur = false;
  bool blur_measured = false;
  GLuint scaled_luminance = 0, gaussian = 0, local_zone = 0, downsample = 0, upsample = 0;
  GLuint zone_window = 0, zone_settle = 0, zone_stencil = 0;  // zones = auto
  GLuint input = 0;   // ours, for images uploaded from the CPU
  GLuint source = 0;  // what this frame's passes read: `input` or the caller's texture
  int uploaded_width = 0, uploaded_height = 0;
  int frame_width = 0, frame_height = 0;
  std::vector<Target> reduction;  // block sums, down to 1x1
  Target state[2];                // adaptation state, ping-pong
  int current_state = 0;
  bool has_state = false;
  Target output;
  GLenum output_format = 0;
  // The local operator's buffers: L, the horizontal blur, V_i and V_{i+1}, the selection
  // (V_m, 1), and a stencil buffer shared by the last three that closes each pixel once its
  // zone is found. Empty while zones == 0.
  Target scaled, blur_tmp, blurred[2], selection;
  GLuint stencil = 0;  // renderbuffer, DEPTH24_STENCIL8
  int current_blur = 0;
  // zones = auto, per 8x8 block: the window along x, and whether some scale could still
  // change the block. Empty unless zones = auto.
  Target window_tmp, unsettled;
  GLuint step = 0;           // R32F beside the first reduction level: each block's largest step
  bool conditional = false;  // conditional rendering exists
  bool inverted = false;     // and its inverted modes (OpenGL 4.5)
  // Which pyramid levels this frame has built (they are built as the scales need them).
  int levels_built = 0;
  // The passes of this frame: [0] unconditional, [r + 1] in conditional region r.
  std::vector<int> pass_counts = {0};
  bool region_open = false;
  // zones = auto, from the newest frame that has reached the CPU: the scales it ran. After a
  // frame with none (every block settled) the next checks once whether the local operator is
  // needed at all, not once a step (each check waits for the GPU on a deferred renderer); so
  // does one after a frame that needed every scale, except every kProbeFrames-th, which looks
  // again for an early stop. The result is the same either way.
  int last_zones_run = -1;
  // zones = auto, for the parameters set: the largest blur's reach in blocks, and the largest
  // mean L1 offset of the blurs (blur_reach, blur_mean_offset).
  int settle_reach = 0;
  double settle_mean_offset = 0;
  int frames_since_probe = 0;  // frames since the last that checked step by step
  bool stepwise = false;       // this frame checks after each step
  // zones = auto: this frame's scales may be left out by conditional rendering, which does
  // not apply to compute dispatches (the blurs then run as fragment passes).
  bool scales_may_skip = false;
  Precision precision = Precision::Fp16;
  BlurMethod blur_method = BlurMethod::Exact;
  GLenum local_format = 0;
  // Pyramid blur: per level k >= 1, the downsampled L, a horizontal pass and the blurred level.
  struct Level {
    Target scaled, tmp, blurred;
  };
  std::vector<Level> levels;  // levels[k - 1]
  ToneMapParams params;
  AdaptationParams adaptation_params;
  FrameStatistics statistics;
  bool input_srgb = false;
  // Statistics travel back through pixel-pack buffers: each frame packs its 1x1 state and
  // range texels into one slot and fences it; a later frame maps the slot once the fence has
  // passed, so no frame waits for the GPU.
  struct StatisticsSlot {
    GLuint buffer = 0;
    GLsync fence = nullptr;
    // The frame's local-operator work, resolved once its queries have results.
    std::vector<GLuint> queries;  // zones = auto: settled blocks, then pixels open per step
    int used_queries = 0;
    std::vector<int> pass_counts;
    int zones = 0;
    long long blocks = 0;
    bool stepwise = false;
  };
  StatisticsSlot statistics_slots[2];
  int next_slot = 0;
  // Timer queries: one per pass while timing is on, summed per stage after the frame.
  bool timing = false;
  bool per_stage = true;  // else one query spans the frame ("frame")
  std::vector<GLuint> query_pool;
  std::vector<std::pair<std::string, GLuint>> queries;
  std::map<std::string, double> stage_ms;
  bool query_open = false;
  GLuint copy = 0;

  void begin(const char* stage) {
    if (!timing) return;
    // Consecutive passes of one stage share a query: each query ends with a glFinish.
    if (query_open && (!per_stage || queries.back().first == stage)) return;
    end();
    if (queries.size() == query_pool.size()) {
      GLuint q = 0;
      gl.GenQueries(1, &q);
      query_pool.push_back(q);
    }
    const GLuint q = query_pool[queries.size()];
    queries.emplace_back(stage, q);
    gl.BeginQuery(GL_TIME_ELAPSED, q);
    query_open = true;
  }

  void end() {
    if (!query_open) return;
    // A deferred renderer (llvmpipe) runs the pass only when flushed: finish inside the query
    // so that it measures the work, not its submission.
    gl.Finish();
    gl.EndQuery(GL_TIME_ELAPSED);
    query_open = false;
  }

  void collect() {
    end();
    stage_ms.clear();
    for (const auto& [stage, q] : queries) {
      GLuint64 ns = 0;
      if (gles) {
        gl.GetQueryObjectui64vEXT(q, GL_QUERY_RESULT, &ns);
      } else {
        gl.GetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);
      }
      stage_ms[stage] += static_cast<double>(ns) * 1e-6;
    }
    queries.clear();
    // EXT_disjoint_timer_query: a disjoint event (clock change, power state) spoils the frame.
    if (gles) {
      GLint disjoint = 0;
      gl.GetIntegerv(GL_GPU_DISJOINT_EXT, &disjoint);
      if (disjoint) stage_ms.clear();
    }
  }

  ~Impl() {
    if (!gl.DeleteProgram) return;
    if (!query_pool.empty())
      gl.DeleteQueries(static_cast<GLsizei>(query_pool.size()), query_pool.data());
    release_local();  // its programs too
    for (GLuint p : {reduce_luminance, reduce, adaptation, tone_map, copy, reduce_compute})
      gl.DeleteProgram(p);
    release(output);
    for (Target& t : reduction) release(t);
    release(state[0]);
    release(state[1]);
    for (StatisticsSlot& slot : statistics_slots) {
      if (slot.fence) gl.DeleteSync(slot.fence);
      gl.DeleteBuffers(1, &slot.buffer);
      if (!slot.queries.empty())
        gl.DeleteQueries(static_cast<GLsizei>(slot.queries.size()), slot.queries.data());
    }
    gl.DeleteTextures(1, &input);
    gl.DeleteVertexArrays(1, &vao);
  }

  void release_local() {
    for (Target* t : {&scaled, &blur_tmp, &blurred[0], &blurred[1], &selection}) release(*t);
    gl.DeleteRenderbuffers(1, &stencil);
    stencil = 0;
    release_levels();
    release_auto();
    for (GLuint* program : {&scaled_luminance, &gaussian, &local_zone, &gaussian_compute}) {
      gl.DeleteProgram(*program);
      *program = 0;
    }
    local_format = 0;
    blur_measured = false;
  }

  void release_auto() {
    release(window_tmp);
    release(unsettled);
    if (step && !reduction.empty()) {
      gl.BindFramebuffer(GL_FRAMEBUFFER, reduction[0].framebuffer);
      gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_TEXTURE_2D, 0, 0);
      const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
      gl.DrawBuffers(2, buffers);
    }
    gl.DeleteTextures(1, &step);
    step = 0;
    // The occlusion queries are zones = auto's too: a frame still using them is read first.
    for (StatisticsSlot& slot : statistics_slots) {
      if (slot.queries.empty()) continue;
      if (slot.fence) collect_statistics(slot, true);
      gl.DeleteQueries(static_cast<GLsizei>(slot.queries.size()), slot.queries.data());
      slot.queries.clear();
      slot.used_queries = 0;
    }
    for (GLuint* program : {&zone_window, &zone_settle, &zone_stencil}) {
      gl.DeleteProgram(*program);
      *program = 0;
    }
  }

  void release_levels() {
    for (Level& l : levels) {
      for (Target* t : {&l.scaled, &l.tmp, &l.blurred}) release(*t);
    }
    levels.clear();
    for (GLuint* program : {&downsample, &upsample}) {
      gl.DeleteProgram(*program);
      *program = 0;
    }
  }

  void release(Target& t) {
    gl.DeleteFramebuffers(1, &t.framebuffer);
    gl.DeleteTextures(1, &t.texture);
    gl.DeleteTextures(1, &t.counts);
    t = Target{};
  }

  // A reduction level: block statistics and, beside them, the sanitising counts.
  Target make_reduction_target(int width, int height) {
    Target t = make_float_target(width, height);
    t.counts = make_texture(width, height, GL_RGBA32UI, GL_RGBA_INTEGER, GL_UNSIGNED_INT);
    gl.BindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, t.counts, 0);
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    gl.DrawBuffers(2, buffers);
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      release(t);
      throw GpuError("a " + std::to_string(width) + "x" + std::to_string(height) +
                     " reduction target is incomplete (status " + hex_code(status) + ")");
    }
    return t;
  }

  // A texture read with texelFetch only (nearest filtering), contents undefined.
  GLuint make_texture(int width, int height, GLenum internal_format, GLenum format, GLenum type) {
    GLuint texture = 0;
    gl.GenTextures(1, &texture);
    gl.BindTexture(GL_TEXTURE_2D, texture);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    // Immutable storage where there is (GL 4.2, ES 3.0): ES binds only such textures as images.
    if (gl.TexStorage2D) {
      gl.TexStorage2D(GL_TEXTURE_2D, 1, internal_format, width, height);
    } else {
      gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, format,
                    type, nullptr);
    }
    return texture;
  }

  Target make_target(int width, int height, GLenum internal_format, GLenum format, GLenum type) {
    Target t{make_texture(width, height, internal_format, format, type), 0, width, height};
    gl.GenFramebuffers(1, &t.framebuffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.texture, 0);
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      release(t);
      throw GpuError("a " + std::to_string(width) + "x" + std::to_string(height) +
                     " render target is incomplete (status " + hex_code(status) + ")");
    }
    return t;
  }

  // The largest L the local operator's buffers hold: half's largest value, or in fp32 2^120,
  // so that no blur, box sum or interpolation of them overflows to +Inf (inf - inf is NaN).
  float storage_max() const { return precision == Precision::Fp16 ? 65504.0f : 0x1p120f; }

  // Every program has u_round_to_half (common.glsl); only the local buffers in fp16 want it.
  void set_rounding(GLuint program) {
    gl.Uniform1i(at(program, "u_round_to_half"), params.zones > 0 && precision == Precision::Fp16);
  }

  // Fragment programs of a feature, built when a frame first needs it.
  void build_programs(std::initializer_list<std::pair<GLuint*, const char*>> programs) {
    const std::string header = version_header(gles);
    for (const auto& [program, fragment] : programs) *program = build_program(gl, header, fragment);
  }

  Target make_float_target(int width, int height) {
    return make_target(width, height, GL_RGBA32F, GL_RGBA, GL_FLOAT);
  }

  // Sizes the reduction chain, the local operator's buffers and (format != 0) our own output
  // target for a frame; nothing is reallocated while size, zones, precision, blur and
  // encoding stay the same.
  void prepare(int width, int height, GLenum format) {
    if (width != frame_width || height != frame_height) {
      for (Target& t : reduction) release(t);
      reduction.clear();
      int w = width, h = height;
      do {
        w = (w + kReductionBlock - 1) / kReductionBlock;
        h = (h + kReductionBlock - 1) / kReductionBlock;
        reduction.push_back(make_reduction_target(w, h));
      } while (w > 1 || h > 1);
      frame_width = width;
      frame_height = height;
      reduction_measured = false;
      blur_measured = false;
      release(output);
      release_local();
    }
    const GLenum wanted = params.zones == 0 ? 0 : precision == Precision::Fp16 ? GL_R16F : GL_R32F;
    if (wanted != local_format) {
      release_local();
      if (wanted) {
        build_programs({{&scaled_luminance, "scaled_luminance.frag"},
                        {&gaussian, "gaussian.frag"},
                        {&local_zone, "local_zone.frag"}});
        build_compute_blur(wanted);
        const GLenum pair = precision == Precision::Fp16 ? GL_RG16F : GL_RG32F;
        for (Target* t : {&scaled, &blur_tmp, &blurred[0], &blurred[1]})
          *t = make_target(width, height, wanted, GL_RED, GL_FLOAT);
        selection = make_target(width, height, pair, GL_RG, GL_FLOAT);
        gl.GenRenderbuffers(1, &stencil);
        gl.BindRenderbuffer(GL_RENDERBUFFER, stencil);
        gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
        gl.BindRenderbuffer(GL_RENDERBUFFER, 0);
        for (Target* t : {&blurred[0], &blurred[1], &selection}) {
          gl.BindFramebuffer(GL_FRAMEBUFFER, t->framebuffer);
          gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                     stencil);
          const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
          if (status != GL_FRAMEBUFFER_COMPLETE) {
            release_local();
            throw GpuError("the local operator's stencil buffer is incomplete (status " +
                           hex_code(status) + ")");
          }
        }
      }
      local_format = wanted;
    }
    const bool auto_wanted = wanted && params.auto_zones;
    if (auto_wanted != (unsettled.texture != 0)) {
      release_auto();
      if (auto_wanted) {
        build_programs({{&zone_window, "zone_window.frag"},
                        {&zone_settle, "zone_settle.frag"},
                        {&zone_stencil, "zone_stencil.frag"}});
        const int w = reduction[0].width, h = reduction[0].height;
        window_tmp = make_target(w, h, GL_RGBA32F, GL_RGBA, GL_FLOAT);
        unsettled = make_target(w, h, GL_R8, GL_RED, GL_UNSIGNED_BYTE);
        step = make_texture(w, h, GL_R32F, GL_RED, GL_FLOAT);
        gl.BindFramebuffer(GL_FRAMEBUFFER, reduction[0].framebuffer);
        gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_TEXTURE_2D, step, 0);
        const GLenum buffers[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                   GL_COLOR_ATTACHMENT2};
        gl.DrawBuffers(3, buffers);
        const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE) {
          release_auto();
          throw GpuError("the reduction's step target is incomplete (status " + hex_code(status) +
                         ")");
        }
      }
    }
    const int needed =
        wanted && blur_method == BlurMethod::Pyramid ? pyramid_level(params.zones - 1) : 0;
    if (static_cast<int>(levels.size()) != needed) {
      release_levels();
      if (needed > 0)
        build_programs({{&downsample, "downsample.frag"}, {&upsample, "upsample.frag"}});
      int w = width, h = height;
      for (int k = 1; k <= needed; ++k) {
        w = (w + 1) / 2;
        h = (h + 1) / 2;
        Level l;
        for (Target* t : {&l.scaled, &l.tmp, &l.blurred})
          *t = make_target(w, h, wanted, GL_RED, GL_FLOAT);
        levels.push_back(l);
      }
    }
    if (format && (!output.texture || output_format != format)) {
      release(output);
      output = format == GL_RGBA32F
                   ? make_float_target(width, height)
                   : make_target(width, height, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE);
      output_format = format;
    }
  }

  void upload(const Image& image) {
    std::vector<float> rgba(image.pixels() * 4);
    for (size_t i = 0; i < image.pixels(); ++i) {
      std::memcpy(&rgba[4 * i], image.pixel(i), 3 * sizeof(float));
      rgba[4 * i + 3] = image.has_alpha() ? image.pixel(i)[3] : 1.0f;
    }
    if (image.width != uploaded_width || image.height != uploaded_height) {
      gl.DeleteTextures(1, &input);
      input = make_texture(image.width, image.height, GL_RGBA32F, GL_RGBA, GL_FLOAT);
      uploaded_width = image.width;
      uploaded_height = image.height;
    }
    source = input;
    gl.BindTexture(GL_TEXTURE_2D, input);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGBA, GL_FLOAT,
                     rgba.data());
  }

  void bind_texture(int unit, GLuint texture) {
    gl.ActiveTexture(GL_TEXTURE0 + unit);
    gl.BindTexture(GL_TEXTURE_2D, texture);
  }

  void draw_into(const Target& t) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
    gl.Viewport(0, 0, t.width, t.height);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    ++pass_counts.back();
  }

  // What follows, up to the next region, runs only if `query` counted samples: on the GPU,
  // without the CPU waiting for it. Without conditional rendering everything runs.
  void begin_region(GLuint query) {
    end_region();
    pass_counts.push_back(0);
    if (!conditional) return;
    if (gles) {
      gl.BeginConditionalRenderNV(query, GL_QUERY_WAIT_NV);
    } else {
      gl.BeginConditionalRender(query, GL_QUERY_WAIT);
    }
    region_open = true;
  }

  void end_region() {
    if (!region_open) return;
    (gles ? gl.EndConditionalRenderNV : gl.EndConditionalRender)();
    region_open = false;
  }

  // The next occlusion query of this frame's slot (GL: samples; ES: any sample).
  GLuint begin_occlusion() {
    StatisticsSlot& slot = statistics_slots[next_slot];
    if (slot.used_queries == static_cast<int>(slot.queries.size())) {
      GLuint q = 0;
      gl.GenQueries(1, &q);
      slot.queries.push_back(q);
    }
    const GLuint q = slot.queries[slot.used_queries++];
    gl.BeginQuery(gles ? GL_ANY_SAMPLES_PASSED : GL_SAMPLES_PASSED, q);
    return q;
  }

  void end_occlusion() { gl.EndQuery(gles ? GL_ANY_SAMPLES_PASSED : GL_SAMPLES_PASSED); }

  GLint at(GLuint program, const char* name) { return gl.GetUniformLocation(program, name); }

  void run(double dt, bool reset, Encoding encoding, unsigned seed, const Target& destination) {
    gl.BindVertexArray(vao);
    // This frame's slot: a frame still in it (two behind) is collected before its queries
    // are reused.
    StatisticsSlot& slot = statistics_slots[next_slot];
    if (slot.fence) collect_statistics(slot, true);
    slot.used_queries = 0;
    pass_counts.assign(1, 0);
    levels_built = 0;
    stepwise = false;

    // Log-average and range: block sums straight from the input, then down to 1x1.
    if (reduction_path == Pipeline::ComputePath::Auto && !reduction_measured) choose_reduction();
    if (params.zones > 0 && blur_path == Pipeline::ComputePath::Auto && !blur_measured)
      choose_blur();
    pass_counts.assign(1, 0);  // the trial passes are not the frame's
    if (!per_stage) begin("frame");
    begin("reduction");
    if (use_compute) {
      reduce_with_compute();
      ++pass_counts.back();
    } else {
      reduce_with_fragments();
    }
    gl.UseProgram(reduce);
    gl.Uniform1i(at(reduce, "u_stats"), 0);
    gl.Uniform1i(at(reduce, "u_counts"), 1);
    gl.Uniform1i(at(reduce, "u_block"), kReductionBlock);
    for (size_t i = 1; i < reduction.size(); ++i) {
      bind_texture(0, reduction[i - 1].texture);
      bind_texture(1, reduction[i - 1].counts);
      gl.Uniform2i(at(reduce, "u_size"), reduction[i - 1].width, reduction[i - 1].height);
      draw_into(reduction[i]);
    }

    // Adaptation, on the GPU: reads the previous state, writes the other one.
    const int next = 1 - current_state;
    begin("adaptation");
    gl.UseProgram(adaptation);
    bind_texture(0, reduction.back().texture);
    bind_texture(1, state[current_state].texture);
    gl.Uniform1i(at(adaptation, "u_stats"), 0);
    gl.Uniform1i(at(adaptation, "u_previous"), 1);
    gl.Uniform1f(at(adaptation, "u_inverse_count"),
                 static_cast<float>(1.0 / (static_cast<double>(frame_width) * frame_height)));
    gl.Uniform1f(at(adaptation, "u_dt"), static_cast<float>(dt));
    gl.Uniform1f(at(adaptation, "u_dt_max"), std::isinf(adaptation_params.dt_max)
                                                 ? -1.0f
                                                 : static_cast<float>(adaptation_params.dt_max));
    gl.Uniform1f(at(adaptation, "u_tau_up"), static_cast<float>(adaptation_params.tau_up));
    gl.Uniform1f(at(adaptation, "u_tau_down"), static_cast<float>(adaptation_params.tau_down));
    gl.Uniform1i(at(adaptation, "u_reset"), reset || !has_state);
    draw_into(state[next]);
    current_state = next;
    has_state = true;

    const GLuint settled_query = params.zones > 0 ? run_local() : 0;

    // The operator and the output encoding. zones = auto: the global operator when every
    // block is settled (only then, with inverted conditions; else always, and overwritten),
    // the local one when some block is not.
    begin("tone_map");
    if (settled_query) {
      if (inverted) gl.BeginConditionalRender(settled_query, GL_QUERY_WAIT_INVERTED);
      draw_tone_map(encoding, seed, destination, false);
      if (inverted) gl.EndConditionalRender();
      begin_region(settled_query);
      draw_tone_map(encoding, seed, destination, true);
      end_region();
      pass_counts.pop_back();
    } else {
      draw_tone_map(encoding, seed, destination, params.zones > 0);
    }
    ++pass_counts.front();  // one tone map a frame (two where the local overwrites the global)
    if (timing) collect();

    queue_statistics();
  }

  void draw_tone_map(Encoding encoding, unsigned seed, const Target& destination, bool local) {
    gl.UseProgram(tone_map);
    bind_texture(0, source);
    bind_texture(1, state[current_state].texture);
    const GLuint p = tone_map;
    bind_texture(2, local ? selection.texture : 0);
    bind_texture(3, local ? unsettled.texture : 0);
    gl.Uniform1i(at(p, "u_selection"), 2);
    gl.Uniform1i(at(p, "u_unsettled"), 3);
    gl.Uniform1i(at(p, "u_local"), local);
    gl.Uniform1i(at(p, "u_blocks"), local && params.auto_zones);
    gl.Uniform1i(at(p, "u_input"), 0);
    gl.Uniform1i(at(p, "u_state"), 1);
    gl.Uniform1f(at(p, "u_key"), static_cast<float>(params.key));
    // Burn-out is the global operator's alone (zones = 0).
    gl.Uniform1i(at(p, "u_white_mode"), params.zones > 0 ? 0 : static_cast<int>(params.white.mode));
    gl.Uniform1f(at(p, "u_white"), static_cast<float>(params.white.value));
    gl.Uniform1f(at(p, "u_saturation"), static_cast<float>(params.saturation));
    gl.Uniform1f(at(p, "u_largest_finite"), FLT_MAX);
    gl.Uniform1f(at(p, "u_storage_max"), storage_max());
    gl.Uniform1i(at(p, "u_input_srgb"), input_srgb);
    gl.Uniform1i(at(p, "u_encoding"), static_cast<int>(encoding));
    gl.Uniform1ui(at(p, "u_seed"), seed);
    gl.BindFramebuffer(GL_FRAMEBUFFER, destination.framebuffer);
    gl.Viewport(0, 0, destination.width, destination.height);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);  // counted by run
  }

  // Packs this frame's state and range texels into its slot (`run` emptied it), with what
  // its queries will need to be read.
  void queue_statistics() {
    StatisticsSlot& slot = statistics_slots[next_slot];
    next_slot = 1 - next_slot;
    slot.pass_counts = pass_counts;
    slot.zones = params.zones;
    slot.stepwise = stepwise;
    slot.blocks = static_cast<long long>(reduction[0].width) * reduction[0].height;
    if (!slot.buffer) {
      gl.GenBuffers(1, &slot.buffer);
      gl.BindBuffer(GL_PIXEL_PACK_BUFFER, slot.buffer);
      gl.BufferData(GL_PIXEL_PACK_BUFFER, kStatisticsBytes, nullptr, GL_STREAM_READ);
    }
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, slot.buffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, state[current_state].framebuffer);
    gl.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, nullptr);
    gl.BindFramebuffer(GL_FRAMEBUFFER, reduction.back().framebuffer);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, reinterpret_cast<void*>(4 * sizeof(float)));
    gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
    gl.ReadPixels(0, 0, 1, 1, GL_RGBA_INTEGER, GL_UNSIGNED_INT,
                  reinterpret_cast<void*>(8 * sizeof(float)));
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    slot.fence = gl.FenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  }

  // Reads a slot whose fence has passed (or, with `wait`, once it passes) into `statistics`.
  bool collect_statistics(StatisticsSlot& slot, bool wait) {
    if (!slot.fence) return false;
    const GLenum status = gl.ClientWaitSync(slot.fence, wait ? GL_SYNC_FLUSH_COMMANDS_BIT : 0,
                                            wait ? GL_TIMEOUT_IGNORED : 0);
    if (status != GL_ALREADY_SIGNALED && status != GL_CONDITION_SATISFIED) return false;
    gl.DeleteSync(slot.fence);
    slot.fence = nullptr;
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, slot.buffer);
    const void* mapped =
        gl.MapBufferRange(GL_PIXEL_PACK_BUFFER, 0, kStatisticsBytes, GL_MAP_READ_BIT);
    if (mapped) {
      float v[8];
      GLuint counts[4];
      std::memcpy(v, mapped, sizeof(v));
      std::memcpy(counts, static_cast<const char*>(mapped) + sizeof(v), sizeof(counts));
      gl.UnmapBuffer(GL_PIXEL_PACK_BUFFER);
      statistics = {std::exp(static_cast<double>(v[3])),
                    v[1],
                    v[6],
                    v[5],
                    {counts[0], counts[1], counts[2], counts[3]}};
      collect_work(slot);
    }
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    return mapped != nullptr;
  }

  // Which regions ran, from the slot's occlusion queries (done: the fence has passed):
  // query 0 counts unsettled blocks and opens region 0 (scales 0 and 1), query j counts the
  // pixels still open after step j - 1 and opens region j.
  void collect_work(const StatisticsSlot& slot) {
    std::vector<GLuint> results(slot.used_queries, 1);
    for (int j = 0; j < slot.used_queries; ++j) {
      gl.GetQueryObjectuiv(slot.queries[j], GL_QUERY_RESULT, &results[j]);
    }
    int passes = slot.pass_counts.empty() ? 0 : slot.pass_counts[0];
    int zones = slot.zones;
    if (slot.used_queries > 0) {
      int regions = 0;
      while (regions < slot.used_queries && (!conditional || results[regions] > 0)) ++regions;
      for (int r = 0; r < regions && r + 1 < static_cast<int>(slot.pass_counts.size()); ++r)
        passes += slot.pass_counts[r + 1];
      // Region 0 computes scales 0 and 1 (one with Z = 1), region j >= 1 scale j + 1, the last
      // region only the closing selection.
      zones = regions == 0 ? 0 : slot.stepwise ? std::min(slot.zones, regions + 1) : slot.zones;
      last_zones_run = zones;
    } else {
      for (size_t r = 1; r < slot.pass_counts.size(); ++r) passes += slot.pass_counts[r];
    }
    statistics.zones_run = zones;
    statistics.passes = passes;
    statistics.blocks = slot.used_queries > 0 ? slot.blocks : 0;
    statistics.unsettled_blocks = slot.used_queries == 0 ? 0
                                  : gles                 ? -1
                                                         : static_cast<long long>(results[0]);
  }

  // The newest statistics that have arrived without waiting (the older slot first).
  void poll_statistics() {
    for (int i = 0; i < 2; ++i) collect_statistics(statistics_slots[(next_slot + i) % 2], false);
  }

  // Waits for the frame just queued: for callers that read the image back anyway.
  void wait_statistics() { collect_statistics(statistics_slots[1 - next_slot], true); }

  // The fragment pass that fills the first reduction level.
  void reduce_with_fragments() {
    gl.UseProgram(reduce_luminance);
    bind_texture(0, source);
    gl.Uniform1i(at(reduce_luminance, "u_input"), 0);
    gl.Uniform2i(at(reduce_luminance, "u_size"), frame_width, frame_height);
    gl.Uniform1i(at(reduce_luminance, "u_block"), kReductionBlock);
    gl.Uniform1f(at(reduce_luminance, "u_delta"), static_cast<float>(params.delta));
    gl.Uniform1f(at(reduce_luminance, "u_largest_finite"), FLT_MAX);
    gl.Uniform1i(at(reduce_luminance, "u_input_srgb"), input_srgb);
    gl.Uniform1i(at(reduce_luminance, "u_step"), step != 0);
    draw_into(reduction[0]);
  }

  // Auto: times the first reduction pass both ways on this frame (once per frame size) and
  // keeps the faster; without compute shaders or timer queries, the fragment path.
  // (No stage query is open between frames, when these run.)
  void choose_reduction() {
    reduction_measured = true;
    use_compute = reduce_compute &&
                  compute_is_faster(
                      gl, gles, [&] { reduce_with_fragments(); }, [&] { reduce_with_compute(); });
  }

  // Auto, for the blurs: times the largest full-resolution blur of the frame both ways, with
  // the selection pass that reads it (on llvmpipe that pass is slower after image stores, so
  // the blur alone would mislead).
  void choose_blur() {
    blur_measured = true;
    use_compute_blur = false;
    if (!gaussian_compute) return;
    int zone = params.zones - 1;
    while (zone > 0 && blur_method == BlurMethod::Pyramid && pyramid_level(zone) > 0) --zone;
    const std::vector<float> weights = blur_weights(tonemap::zone_scale(zone));
    current_blur = 0;
    const bool was_timing = timing;  // the trial's own query times it: no stage queries
    timing = false;
    use_compute_blur = compute_is_faster(
        gl, gles,
        [&] {
          blur_with_fragments(weights, scaled, blur_tmp, blurred[1]);
          select(zone, false);
        },
        [&] {
          blur_with_compute(weights, scaled, blur_tmp, blurred[1]);
          select(zone, false);
        });
    timing = was_timing;
  }

  void build_compute_blur(GLenum storage) {
    if (!compute_capable || (gles && storage != GL_R32F)) return;
    try {
      gaussian_compute = build_compute_program(
          gl, gles, "gaussian.comp",
          storage == GL_R32F ? "#define STORAGE_FORMAT r32f\n" : "#define STORAGE_FORMAT r16f\n");
    } catch (const GpuError&) {
      gaussian_compute = 0;  // the fragment passes serve
    }
    use_compute_blur = gaussian_compute && blur_path == Pipeline::ComputePath::Compute;
  }

  // The first reduction level by compute: one work group of 8x8 invocations per block.
  void reduce_with_compute() {
    const ImageUnitsKept kept(gl);
    const GLuint p = reduce_compute;
    gl.UseProgram(p);
    bind_texture(0, source);
    gl.Uniform1i(at(p, "u_input"), 0);
    gl.Uniform2i(at(p, "u_size"), frame_width, frame_height);
    gl.Uniform1f(at(p, "u_delta"), static_cast<float>(params.delta));
    gl.Uniform1f(at(p, "u_largest_finite"), FLT_MAX);
    gl.Uniform1i(at(p, "u_input_srgb"), input_srgb);
    gl.Uniform1i(at(p, "u_step"), step != 0);
    gl.BindImageTexture(0, reduction[0].texture, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    gl.BindImageTexture(1, reduction[0].counts, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32UI);
    if (step) gl.BindImageTexture(2, step, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
    gl.DispatchCompute(static_cast<GLuint>(reduction[0].width),
                       static_cast<GLuint>(reduction[0].height), 1);
    // What follows reads the level as a texture, or packs it from its framebuffer.
    gl.MemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT |
                     GL_PIXEL_BUFFER_BARRIER_BIT);
  }

  bool compute_blurs() const { return use_compute_blur && gaussian_compute && !scales_may_skip; }

  static std::vector<float> blur_weights(double s) {
    const std::vector<double> kernel = tonemap::gaussian_kernel(s);
    return {kernel.begin(), kernel.end()};
  }

  // The uniforms both blur programs share.
  void set_blur_uniforms(GLuint program, const std::vector<float>& weights) {
    gl.UseProgram(program);
    set_rounding(program);
    gl.Uniform1i(at(program, "u_source"), 0);
    gl.Uniform1i(at(program, "u_radius"), static_cast<int>(weights.size() / 2));
    gl.Uniform1fv(at(program, "u_weights"), static_cast<GLsizei>(weights.size()), weights.data());
  }

  void blur_with_fragments(const std::vector<float>& weights, const Target& source,
                           const Target& tmp, const Target& into) {
    set_blur_uniforms(gaussian, weights);
    bind_texture(0, source.texture);
    gl.Uniform2i(at(gaussian, "u_direction"), 1, 0);
    draw_into(tmp);
    bind_texture(0, tmp.texture);
    gl.Uniform2i(at(gaussian, "u_direction"), 0, 1);
    draw_into(into);
  }

  // One work group a run of 128 texels of a row (then a column). Every pixel is written: the
  // stencil test that spares closed pixels in the fragment path does not apply, and what it
  // would have spared is never read.
  void blur_with_compute(const std::vector<float>& weights, const Target& source, const Target& tmp,
                         const Target& into) {
    const ImageUnitsKept kept(gl);
    set_blur_uniforms(gaussian_compute, weights);
    const GLenum format = local_format == GL_R32F ? GL_R32F : GL_R16F;
    const auto pass = [&](const Target& from, const Target& to, bool along_x) {
      bind_texture(0, from.texture);
      gl.BindImageTexture(0, to.texture, 0, GL_FALSE, 0, GL_WRITE_ONLY, format);
      gl.Uniform2i(at(gaussian_compute, "u_direction"), along_x ? 1 : 0, along_x ? 0 : 1);
      const int length = along_x ? to.width : to.height, lines = along_x ? to.height : to.width;
      gl.DispatchCompute(static_cast<GLuint>((length + 127) / 128), static_cast<GLuint>(lines), 1);
      // Read next as a texture, or written by a later pass into its framebuffer.
      gl.MemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT |
                       GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
      ++pass_counts.back();
    };
    pass(source, tmp, true);
    pass(tmp, into, false);
    // Mesa holds the next program made current as the compute stage's until a compute
    // program is current again, so a deleted fragment program would outlive its deletion.
    gl.UseProgram(0);
  }

  // Two passes of the separable Gaussian of scale `s`: source -> tmp -> into.
  void separable_blur(double s, const Target& source, const Target& tmp, const Target& into) {
    const std::vector<float> weights = blur_weights(s);
    begin("blur");
    if (compute_blurs()) {
      blur_with_compute(weights, source, tmp, into);
    } else {
      blur_with_fragments(weights, source, tmp, into);
    }
  }

  void blur(int zone, Target& into) {
    const int k = blur_method == BlurMethod::Pyramid ? pyramid_level(zone) : 0;
    if (k == 0) {
      separable_blur(tonemap::zone_scale(zone), scaled, blur_tmp, into);
      return;
    }
    build_levels(k);
    Level& level = levels[k - 1];
    separable_blur(pyramid_scale(zone, k), level.scaled, level.tmp, level.blurred);
    begin("upsample");
    gl.UseProgram(upsample);
    set_rounding(upsample);
    bind_texture(0, level.blurred.texture);
    gl.Uniform1i(at(upsample, "u_source"), 0);
    gl.Uniform1f(at(upsample, "u_factor"), static_cast<float>(1 << k));
    draw_into(into);
  }

  // The pyramid of L up to level k, built as the scales reach it (none a frame never uses).
  void build_levels(int k) {
    if (levels_built >= k) return;
    begin("downsample");
    gl.UseProgram(downsample);
    set_rounding(downsample);
    gl.Uniform1i(at(downsample, "u_source"), 0);
    for (; levels_built < k; ++levels_built) {
      const int i = levels_built;
      bind_texture(0, i == 0 ? scaled.texture : levels[i - 1].scaled.texture);
      draw_into(levels[i].scaled);
    }
  }

  // Pixels still open (stencil 0) with |activity| > epsilon take V_i and are closed; the
  // last step gives every open pixel V_i.
  void select(int zone, bool last) {
    begin("selection");
    gl.UseProgram(local_zone);
    bind_texture(1, blurred[current_blur].texture);
    bind_texture(2, blurred[1 - current_blur].texture);
    gl.Uniform1i(at(local_zone, "u_current"), 1);
    gl.Uniform1i(at(local_zone, "u_next"), 2);
    const double s = tonemap::zone_scale(zone);
    gl.Uniform1f(at(local_zone, "u_sharpening"),
                 static_cast<float>(std::exp2(params.phi) * params.key / (s * s)));
    gl.Uniform1f(at(local_zone, "u_epsilon"), static_cast<float>(params.epsilon));
    gl.Uniform1i(at(local_zone, "u_last"), last);
    gl.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    draw_into(selection);
    gl.StencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  }

  // zones = auto: counts the pixels still open (stencil 0) into the next occlusion query, on
  // which the next region depends.
  GLuint count_open() {
    gl.UseProgram(zone_stencil);
    gl.Uniform1i(at(zone_stencil, "u_mark"), 0);
    gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    const GLuint q = begin_occlusion();
    draw_into(selection);
    end_occlusion();
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    return q;
  }

  // zones = auto, at block resolution: the window of every block, then which blocks some
  // scale could still change (counted by the returned query).
  GLuint settle_blocks() {
    begin("settle");
    const int reach = settle_reach;
    gl.UseProgram(zone_window);
    bind_texture(0, reduction[0].texture);
    bind_texture(1, step);
    gl.Uniform1i(at(zone_window, "u_stats"), 0);
    gl.Uniform1i(at(zone_window, "u_step"), 1);
    gl.Uniform1i(at(zone_window, "u_reach"), reach);
    draw_into(window_tmp);
    gl.UseProgram(zone_settle);
    bind_texture(0, window_tmp.texture);
    bind_texture(1, reduction[0].texture);
    bind_texture(2, state[current_state].texture);
    const GLuint p = zone_settle;
    gl.Uniform1i(at(p, "u_window"), 0);
    gl.Uniform1i(at(p, "u_stats"), 1);
    gl.Uniform1i(at(p, "u_state"), 2);
    gl.Uniform1i(at(p, "u_reach"), reach);
    gl.Uniform1f(at(p, "u_mean_offset"), static_cast<float>(settle_mean_offset));
    gl.Uniform1f(at(p, "u_key"), static_cast<float>(params.key));
    gl.Uniform1f(at(p, "u_saturation"), static_cast<float>(params.saturation));
    gl.Uniform1f(at(p, "u_tolerance"), static_cast<float>(params.zone_tolerance));
    gl.Uniform1f(at(p, "u_storage_max"), storage_max());
    // Half rounds to 2^-11 relative at each store: L, and up to three passes of each blur.
    gl.Uniform1f(at(p, "u_storage_slack"), precision == Precision::Fp16 ? 4.0f / 2048.0f : 0.0f);
    const GLfloat zero[4] = {0, 0, 0, 0};
    gl.BindFramebuffer(GL_FRAMEBUFFER, unsettled.framebuffer);
    gl.ClearBufferfv(GL_COLOR, 0, zero);
    const GLuint q = begin_occlusion();
    draw_into(unsettled);
    end_occlusion();
    return q;
  }

  // zones = auto: closes (stencil 1) the pixels of settled blocks.
  void mark_settled() {
    gl.UseProgram(zone_stencil);
    bind_texture(0, unsettled.texture);
    gl.Uniform1i(at(zone_stencil, "u_unsettled"), 0);
    gl.Uniform1i(at(zone_stencil, "u_mark"), 1);
    gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    gl.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    draw_into(selection);
    gl.StencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  }

  // Eq. 4 and 5: the blurs at s_i = 1.6^i with the reference's kernels, then the cumulative
  // selection of V_m, two V buffers at a time. The stencil test keeps every full-resolution
  // pass after the blurs' first direction to the pixels still without their zone. With
  // zones = auto each further scale runs only while the previous step left a pixel open, and
  // none when every block is settled (those take V = L, the global operator). Returns the
  // query of unsettled blocks (zones = auto) or 0.
  GLuint run_local() {
    const bool adaptive = params.auto_zones;
    const GLint zero_stencil = 0;
    gl.Enable(GL_STENCIL_TEST);
    gl.StencilMask(0xff);
    gl.StencilFunc(GL_EQUAL, 0, 0xff);
    gl.StencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    const GLuint settled_query = adaptive ? settle_blocks() : 0;
    if (adaptive) begin_region(settled_query);
    const bool needed_all = last_zones_run == params.zones && frames_since_probe < kProbeFrames;
    stepwise = adaptive && conditional && last_zones_run != 0 && !needed_all;
    // A frame after one that needed every scale (a photograph) runs them all unless every
    // block settles: there the compute blurs may serve; elsewhere scales are skipped.
    scales_may_skip = adaptive && conditional && (stepwise || last_zones_run != params.zones);
    frames_since_probe = stepwise ? 0 : std::min(frames_since_probe + 1, kProbeFrames);
    gl.BindFramebuffer(GL_FRAMEBUFFER, selection.framebuffer);
    gl.ClearBufferiv(GL_STENCIL, 0, &zero_stencil);
    if (adaptive) mark_settled();
    begin("scaled_luminance");
    gl.UseProgram(scaled_luminance);
    set_rounding(scaled_luminance);
    bind_texture(0, source);
    bind_texture(1, state[current_state].texture);
    gl.Uniform1i(at(scaled_luminance, "u_input"), 0);
    gl.Uniform1i(at(scaled_luminance, "u_state"), 1);
    gl.Uniform1f(at(scaled_luminance, "u_key"), static_cast<float>(params.key));
    gl.Uniform1f(at(scaled_luminance, "u_largest_finite"), FLT_MAX);
    gl.Uniform1i(at(scaled_luminance, "u_input_srgb"), input_srgb);
    gl.Uniform1f(at(scaled_luminance, "u_storage_max"), storage_max());
    draw_into(scaled);
    current_blur = 0;
    blur(0, blurred[current_blur]);
    for (int i = 0; i + 1 < params.zones; ++i) {
      if (stepwise && i > 0) begin_region(count_open());
      blur(i + 1, blurred[1 - current_blur]);
      select(i, false);
      current_blur = 1 - current_blur;
    }
    if (stepwise && params.zones > 1) begin_region(count_open());
    select(params.zones - 1, true);
    end_region();
    gl.Disable(GL_STENCIL_TEST);
    return settled_query;
  }

  Plane read_plane(const Target& t) {
    std::vector<float> rgba(static_cast<size_t>(t.width) * t.height * 4);
    gl.BindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl.ReadPixels(0, 0, t.width, t.height, GL_RGBA, GL_FLOAT, rgba.data());
    Plane out(t.width, t.height, 1);
    for (size_t i = 0; i < out.pixels(); ++i) out.data[i] = rgba[4 * i];
    return out;
  }

  void check_error(const char* where) {
    const GLenum e = gl.GetError();
    if (e != GL_NO_ERROR) throw GpuError("GL error " + hex_code(e) + " " + where);
  }
};

std::unique_ptr<Pipeline> Pipeline::create(ProcLoader loader) {
  auto impl = std::make_unique<Impl>();
  impl->gles = load_gl(impl->gl, loader);
  GladGLContext& gl = impl->gl;
  const std::string header = version_header(impl->gles);
  impl->reduce_luminance = build_program(gl, header, "reduce_luminance.frag");
  impl->compute_capable = has_compute(gl, impl->gles);
  if (impl->compute_capable) {
    try {
      impl->reduce_compute = build_compute_program(gl, impl->gles, "reduce_luminance.comp");
    } catch (const GpuError&) {
      impl->reduce_compute = 0;  // the fragment path serves
    }
  }
  impl->reduce = build_program(gl, header, "reduce.frag");
  impl->adaptation = build_program(gl, header, "adaptation.frag");
  impl->tone_map = build_program(gl, header, "tone_map.frag");
  impl->conditional = impl->gles ? gl.NV_conditional_render && gl.BeginConditionalRenderNV
                                 : gl.BeginConditionalRender != nullptr;
  impl->inverted = !impl->gles && gl.VERSION_4_5;
  // The local operator's programs are built with its buffers, when a frame first needs them.
  gl.GenVertexArrays(1, &impl->vao);
  for (Target& t : impl->state) t = impl->make_float_target(1, 1);
  // No glGetError here: the caller may have errors pending that are theirs to read. Programs
  // that do not link and incomplete targets have thrown already.
  return std::unique_ptr<Pipeline>(new Pipeline(std::move(impl)));
}

Pipeline::Pipeline(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Pipeline::~Pipeline() = default;

void Pipeline::set_parameters(const ToneMapParams& params, const AdaptationParams& adaptation,
                              Precision precision, BlurMethod blur) {
  params.validate();
  adaptation.validate();
  impl_->params = params;
  impl_->adaptation_params = adaptation;
  impl_->precision = precision;
  impl_->blur_method = blur;
  int reach = 0;
  double mean_offset = 0;
  for (int z = 0; z < params.zones; ++z) {
    reach = std::max(reach, blur_reach(z, blur));
    mean_offset = std::max(mean_offset, blur_mean_offset(z, blur));
  }
  impl_->settle_reach = (reach + kReductionBlock - 1) / kReductionBlock;
  impl_->settle_mean_offset = mean_offset;
}

Plane Pipeline::read_stage(Stage stage) {
  const StateGuard guard(impl_->gl, impl_->gles);
  if (impl_->local_format == 0) throw GpuError("read_stage: no local-operator frame has run");
  switch (stage) {
    case Stage::ScaledLuminance:
      return impl_->read_plane(impl_->scaled);
    case Stage::LargestConvolution: {
      // Recomputed at every pixel, unconditionally (the frame may have stopped earlier).
      Pipeline::Impl& p = *impl_;
      p.gl.BindVertexArray(p.vao);
      p.pass_counts.assign(1, 0);
      p.levels_built = 0;
      p.blur(p.params.zones - 1, p.blurred[p.current_blur]);
      return p.read_plane(p.blurred[p.current_blur]);
    }
    case Stage::LocalLuminance:
      break;
  }
  return impl_->read_plane(impl_->selection);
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
  const StateGuard guard(impl_->gl, impl_->gles);
  impl_->prepare(image.width, image.height, GL_RGBA32F);
  impl_->upload(image);
  impl_->run(dt, reset, Encoding::Linear, 0, impl_->output);
  impl_->wait_statistics();
  return convert_raster<double>(read_output<float>(*impl_, image, GL_FLOAT));
}

Image8 Pipeline::process_srgb8(const Image& image, double dt, bool reset, bool dither,
                               unsigned seed) {
  const StateGuard guard(impl_->gl, impl_->gles);
  impl_->prepare(image.width, image.height, GL_RGBA8);
  impl_->upload(image);
  impl_->run(dt, reset, dither ? Encoding::SrgbDither : Encoding::Srgb, seed, impl_->output);
  impl_->wait_statistics();
  return read_output<unsigned char>(*impl_, image, GL_UNSIGNED_BYTE);
}

FrameStatistics Pipeline::last_statistics() const {
  return impl_->statistics;
}

bool Pipeline::set_timing(bool enabled, bool per_stage) {
  Impl& p = *impl_;
  const bool was = p.timing;
  p.per_stage = per_stage;
  // ES has GL timer queries through EXT_disjoint_timer_query only.
  p.timing = enabled && (!p.gles || (p.gl.EXT_disjoint_timer_query && p.gl.GetQueryObjectui64vEXT));
  if (p.timing && !was) {
    // llvmpipe times the first draw of a context from time 0 (hours): spend it on a 1x1
    // draw of our own, outside any frame.
    const StateGuard guard(p.gl, p.gles);
    Target scratch = p.make_float_target(1, 1);
    p.gl.BindVertexArray(p.vao);
    p.gl.UseProgram(p.reduce);
    p.begin("warm-up");
    p.draw_into(scratch);
    p.collect();
    p.stage_ms.clear();
    p.release(scratch);
  }
  return p.timing;
}

std::map<std::string, double> Pipeline::last_stage_ms() const {
  return impl_->stage_ms;
}

double Pipeline::copy_ms(int width, int height, int repeats) {
  const StateGuard guard(impl_->gl, impl_->gles);
  Impl& p = *impl_;
  GladGLContext& gl = p.gl;
  if (!p.copy) p.copy = build_program(gl, version_header(p.gles), "copy.frag");
  Target source = p.make_target(width, height, GL_RGBA16F, GL_RGBA, GL_FLOAT);
  Target target = p.make_target(width, height, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE);
  gl.BindVertexArray(p.vao);
  gl.UseProgram(p.copy);
  gl.Uniform1i(p.at(p.copy, "u_source"), 0);
  p.bind_texture(0, source.texture);
  GLuint query = 0;
  gl.GenQueries(1, &query);
  std::vector<double> ms;
  for (int i = 0; i < std::max(1, repeats) + 1; ++i) {  // the first run warms up
    gl.BeginQuery(GL_TIME_ELAPSED, query);
    p.draw_into(target);
    gl.Finish();
    gl.EndQuery(GL_TIME_ELAPSED);
    GLuint64 ns = 0;
    gl.GetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
    if (i > 0) ms.push_back(static_cast<double>(ns) * 1e-6);
  }
  gl.DeleteQueries(1, &query);
  p.release(source);
  p.release(target);
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

void Pipeline::process_texture(unsigned texture, int width, int height, double dt, bool reset,
                               unsigned framebuffer, Encoding encoding, unsigned seed) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("process_texture: empty frame");
  const StateGuard guard(impl_->gl, impl_->gles);
  impl_->prepare(width, height, 0);
  impl_->poll_statistics();
  impl_->source = texture;
  impl_->run(dt, reset, encoding, seed, Target{0, framebuffer, width, height});
}

bool Pipeline::set_reduction_path(ComputePath path) {
  Impl& p = *impl_;
  p.reduction_path = path;
  p.reduction_measured = false;
  p.use_compute = path == ComputePath::Compute && p.reduce_compute != 0;
  return path != ComputePath::Compute || p.reduce_compute != 0;
}

bool Pipeline::set_blur_path(ComputePath path) {
  Impl& p = *impl_;
  p.blur_path = path;
  p.blur_measured = false;
  p.use_compute_blur = path == ComputePath::Compute && p.gaussian_compute != 0;
  return path != ComputePath::Compute || p.compute_capable;
}

bool Pipeline::compute_blur() const {
  return impl_->compute_blurs();
}

bool Pipeline::conditional_rendering() const {
  return impl_->conditional;
}

bool Pipeline::compute() const {
  return impl_->use_compute;
}

void Pipeline::abandon() {
  impl_->gl = GladGLContext{};
}

void Pipeline::set_input_encoding(bool srgb) {
  impl_->input_srgb = srgb;
}

}  // namespace tonemap::gpu
