#include "gpu/gaussian.hpp"

#include <algorithm>
#include <cmath>

#include "gpu/compute_pass.hpp"
#include "gpu/gaussian_packed.hpp"
#include "gpu/program.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::gpu {

namespace {

constexpr double kPyramidSigma = 1.5;

std::vector<float> weights_of(double scale) {
  const std::vector<double> kernel = gaussian_kernel(scale);
  return {kernel.begin(), kernel.end()};
}

}  // namespace

int pyramid_level(int zone) {
  const double sigma = zone_scale(zone) / 4.0;
  return std::max(0, static_cast<int>(std::floor(std::log2(sigma / kPyramidSigma))));
}

// Downsampling by a box of 2^k has variance (4^k - 1) / 12, the reference's kernel
// sigma^2 + 1/12, bilinear upsampling (a tent) 4^k / 6.
double pyramid_scale(int zone, int level) {
  const double sigma = zone_scale(zone) / 4.0;
  const double f = std::ldexp(1.0, 2 * level);  // 4^k
  const double low = (sigma * sigma + 1.0 / 12.0 - (f - 1.0) / 12.0 - f / 6.0) / f - 1.0 / 12.0;
  return 4.0 * std::sqrt(std::max(low, 0.0625));
}

// At pyramid level k: the low-resolution radius r plus the box and the bilinear tap, within
// 2^k (r + 1.5).
namespace {

// The level the pyramid or the exact blurs (0) blur `zone` at.
int level_of(int zone, BlurMethod method) {
  return method == BlurMethod::Pyramid ? pyramid_level(zone) : 0;
}

}  // namespace

int blur_reach(int zone, BlurMethod method) {
  if (method == BlurMethod::Multiscale) return packed_reach(zone);
  const int k = level_of(zone, method);
  if (k == 0) return gaussian_radius(zone_scale(zone));
  return (gaussian_radius(pyramid_scale(zone, k)) + 2) << k;
}

// For the pyramid: the box, the low-resolution kernel and the bilinear taps, followed in 1-D
// at every phase of p.
double blur_mean_offset(int zone, BlurMethod method) {
  if (method == BlurMethod::Multiscale) return packed_mean_offset(zone);
  const int k = level_of(zone, method);
  const std::vector<double> w = gaussian_kernel(k == 0 ? zone_scale(zone) : pyramid_scale(zone, k));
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

GaussianStage::GaussianStage(Passes& passes) : passes_(passes), gl_(passes.gl) {}

GaussianStage::~GaussianStage() {
  if (gl_.DeleteProgram) release_all();
}

void GaussianStage::release_all() {
  release(gl_, tmp_);
  for (Level& l : levels_) {
    for (Target* t : {&l.scaled, &l.tmp, &l.blurred}) release(gl_, *t);
  }
  levels_.clear();
  for (GLuint* p : {&fragment_, &compute_, &downsample_, &upsample_}) {
    gl_.DeleteProgram(*p);
    *p = 0;
  }
  storage_ = 0;
  zones_ = 0;
  width_ = height_ = 0;
  measured_ = false;
}

void GaussianStage::configure(int width, int height, GLenum storage, BlurMethod method, int zones) {
  const int needed = zones > 0 && method == BlurMethod::Pyramid ? pyramid_level(zones - 1) : 0;
  if (zones == 0 || storage != storage_ || width != width_ || height != height_) {
    release_all();
    if (zones == 0) return;
    const std::string header = version_header(passes_.gles);
    fragment_ = build_program(gl_, header, "gaussian.frag");
    // The compute twin writes r16f or r32f images; ES has no r16f image format.
    if (passes_.compute && (!passes_.gles || storage == GL_R32F)) {
      try {
        compute_ = build_compute_program(
            gl_, passes_.gles, "gaussian.comp",
            storage == GL_R32F ? "#define STORAGE_FORMAT r32f\n" : "#define STORAGE_FORMAT r16f\n");
      } catch (const GpuError&) {
        compute_ = 0;  // the fragment passes serve
      }
    }
    use_compute_ = compute_ && path_ == Pipeline::ComputePath::Compute;
    tmp_ = make_target(gl_, width, height, storage, GL_RED, GL_FLOAT);
    storage_ = storage;
    width_ = width;
    height_ = height;
  }
  zones_ = zones;
  method_ = method;
  if (static_cast<int>(levels_.size()) == needed) return;
  for (Level& l : levels_) {
    for (Target* t : {&l.scaled, &l.tmp, &l.blurred}) release(gl_, *t);
  }
  levels_.clear();
  if (needed > 0 && !downsample_) {
    const std::string header = version_header(passes_.gles);
    downsample_ = build_program(gl_, header, "gaussian_downsample.frag");
    upsample_ = build_program(gl_, header, "gaussian_upsample.frag");
  }
  int w = width, h = height;
  for (int k = 1; k <= needed; ++k) {
    w = (w + 1) / 2;
    h = (h + 1) / 2;
    Level l;
    for (Target* t : {&l.scaled, &l.tmp, &l.blurred})
      *t = make_target(gl_, w, h, storage, GL_RED, GL_FLOAT);
    levels_.push_back(l);
  }
}

bool GaussianStage::set_path(Pipeline::ComputePath path) {
  path_ = path;
  measured_ = false;
  use_compute_ = path == Pipeline::ComputePath::Compute && compute_ != 0;
  return path != Pipeline::ComputePath::Compute || passes_.compute;
}

void GaussianStage::choose_path(int zone, const Target& scaled, const Target& into,
                                const std::function<void()>& reader) {
  if (path_ != Pipeline::ComputePath::Auto || measured_) return;
  measured_ = true;
  use_compute_ = false;
  if (!compute_) return;
  const std::vector<float> weights = weights_of(zone_scale(zone));
  passes_.timer.pause(true);  // the trial times itself
  use_compute_ = compute_is_faster(
      gl_,
      [&] {
        by_fragments(weights, scaled, tmp_, into);
        reader();
      },
      [&] {
        by_compute(weights, scaled, tmp_, into);
        reader();
      });
  passes_.timer.pause(false);
}

void GaussianStage::set_uniforms(GLuint program, const std::vector<float>& weights) {
  passes_.use(program);
  gl_.Uniform1i(passes_.uniform(program, "u_round_to_half"), storage_ == GL_R16F);
  gl_.Uniform1i(passes_.uniform(program, "u_source"), 0);
  gl_.Uniform1i(passes_.uniform(program, "u_radius"), static_cast<int>(weights.size() / 2));
  gl_.Uniform1fv(passes_.uniform(program, "u_weights"), static_cast<GLsizei>(weights.size()),
                 weights.data());
}

void GaussianStage::by_fragments(const std::vector<float>& weights, const Target& source,
                                 const Target& tmp, const Target& into) {
  set_uniforms(fragment_, weights);
  passes_.bind_texture(0, source.texture);
  gl_.Uniform2i(passes_.uniform(fragment_, "u_direction"), 1, 0);
  passes_.draw_into(tmp);
  passes_.bind_texture(0, tmp.texture);
  gl_.Uniform2i(passes_.uniform(fragment_, "u_direction"), 0, 1);
  passes_.draw_into(into);
}

// One work group a run of 128 texels of a row (then a column). Every pixel is written: the
// stencil test that spares closed pixels in the fragment path does not apply, and what it
// would have spared is never read.
void GaussianStage::by_compute(const std::vector<float>& weights, const Target& source,
                               const Target& tmp, const Target& into) {
  const ImageUnitsKept kept(gl_);
  set_uniforms(compute_, weights);
  const auto pass = [&](const Target& from, const Target& to, bool along_x) {
    passes_.bind_texture(0, from.texture);
    gl_.BindImageTexture(0, to.texture, 0, GL_FALSE, 0, GL_WRITE_ONLY, storage_);
    gl_.Uniform2i(passes_.uniform(compute_, "u_direction"), along_x ? 1 : 0, along_x ? 0 : 1);
    const int length = along_x ? to.width : to.height, lines = along_x ? to.height : to.width;
    gl_.DispatchCompute(static_cast<GLuint>((length + 127) / 128), static_cast<GLuint>(lines), 1);
    // Read next as a texture, or written by a later pass into its framebuffer.
    gl_.MemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT |
                      GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    passes_.count();
  };
  pass(source, tmp, true);
  pass(tmp, into, false);
  // Mesa holds the next program made current as the compute stage's until a compute
  // program is current again, so a deleted fragment program would outlive its deletion.
  gl_.UseProgram(0);
}

void GaussianStage::separable(double scale, const Target& source, const Target& tmp,
                              const Target& into) {
  const std::vector<float> weights = weights_of(scale);
  passes_.timer.begin(kName);
  if (compute()) {
    by_compute(weights, source, tmp, into);
  } else {
    by_fragments(weights, source, tmp, into);
  }
}

void GaussianStage::blur(int zone, const Target& scaled, const Target& into) {
  const int k = method_ == BlurMethod::Pyramid ? pyramid_level(zone) : 0;
  if (k == 0) {
    separable(zone_scale(zone), scaled, tmp_, into);
    return;
  }
  build_levels(k, scaled);
  Level& level = levels_[k - 1];
  separable(pyramid_scale(zone, k), level.scaled, level.tmp, level.blurred);
  passes_.use(upsample_);
  gl_.Uniform1i(passes_.uniform(upsample_, "u_round_to_half"), storage_ == GL_R16F);
  passes_.bind_texture(0, level.blurred.texture);
  gl_.Uniform1i(passes_.uniform(upsample_, "u_source"), 0);
  gl_.Uniform1f(passes_.uniform(upsample_, "u_factor"), static_cast<float>(1 << k));
  passes_.draw_into(into);
}

// The pyramid of L up to level k, built as the scales reach it (none a frame never uses).
void GaussianStage::build_levels(int k, const Target& scaled) {
  if (levels_built_ >= k) return;
  passes_.timer.begin(kName);
  passes_.use(downsample_);
  gl_.Uniform1i(passes_.uniform(downsample_, "u_round_to_half"), storage_ == GL_R16F);
  gl_.Uniform1i(passes_.uniform(downsample_, "u_source"), 0);
  for (; levels_built_ < k; ++levels_built_) {
    const int i = levels_built_;
    passes_.bind_texture(0, i == 0 ? scaled.texture : levels_[i - 1].scaled.texture);
    passes_.draw_into(levels_[i].scaled);
  }
}

}  // namespace tonemap::gpu
