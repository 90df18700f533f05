#include <glad/gl.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <vector>

#include "gpu/program.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

namespace {

constexpr int kReductionBlock = 8;  // each reduction texel sums an 8x8 block

// A colour texture with its framebuffer.
struct Target {
  GLuint texture = 0;
  GLuint framebuffer = 0;
  int width = 0;
  int height = 0;
};

enum class OutputEncoding { Linear = 0, Srgb = 1, SrgbDither = 2 };

}  // namespace

struct Pipeline::Impl {
  GladGLContext gl{};
  bool gles = false;
  GLuint vao = 0;
  GLuint reduce_luminance = 0, reduce = 0, adaptation = 0, global_operator = 0;
  GLuint input = 0;
  int input_width = 0, input_height = 0;
  std::vector<Target> reduction;  // block sums, down to 1x1
  Target state[2];                // adaptation state, ping-pong
  int current_state = 0;
  bool has_state = false;
  Target output;
  GLenum output_format = 0;
  ToneMapParams params;
  AdaptationParams adaptation_params;
  FrameStatistics statistics;

  ~Impl() {
    if (!gl.DeleteProgram) return;
    for (GLuint p : {reduce_luminance, reduce, adaptation, global_operator}) gl.DeleteProgram(p);
    release(output);
    for (Target& t : reduction) release(t);
    release(state[0]);
    release(state[1]);
    gl.DeleteTextures(1, &input);
    gl.DeleteVertexArrays(1, &vao);
  }

  void release(Target& t) {
    gl.DeleteFramebuffers(1, &t.framebuffer);
    gl.DeleteTextures(1, &t.texture);
    t = Target{};
  }

  Target make_target(int width, int height, GLenum internal_format, GLenum format, GLenum type) {
    Target t{0, 0, width, height};
    gl.GenTextures(1, &t.texture);
    gl.BindTexture(GL_TEXTURE_2D, t.texture);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, format,
                  type, nullptr);
    gl.GenFramebuffers(1, &t.framebuffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.texture, 0);
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      release(t);
      throw GpuError("a " + std::to_string(width) + "x" + std::to_string(height) +
                     " render target is incomplete (status 0x" + std::to_string(status) + ")");
    }
    return t;
  }

  Target make_float_target(int width, int height) {
    return make_target(width, height, GL_RGBA32F, GL_RGBA, GL_FLOAT);
  }

  // Sizes the input texture, the reduction chain and the output for a frame; nothing is
  // reallocated while the size and encoding stay the same.
  void prepare(int width, int height, GLenum format) {
    if (width != input_width || height != input_height) {
      gl.DeleteTextures(1, &input);
      gl.GenTextures(1, &input);
      gl.BindTexture(GL_TEXTURE_2D, input);
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
      for (Target& t : reduction) release(t);
      reduction.clear();
      int w = width, h = height;
      do {
        w = (w + kReductionBlock - 1) / kReductionBlock;
        h = (h + kReductionBlock - 1) / kReductionBlock;
        reduction.push_back(make_float_target(w, h));
      } while (w > 1 || h > 1);
      input_width = width;
      input_height = height;
      release(output);
    }
    if (!output.texture || output_format != format) {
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
  }

  GLint at(GLuint program, const char* name) { return gl.GetUniformLocation(program, name); }

  void run(double dt, bool reset, OutputEncoding encoding, unsigned seed) {
    gl.BindVertexArray(vao);
    gl.Disable(GL_BLEND);
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_SCISSOR_TEST);
    gl.Disable(GL_CULL_FACE);

    // Log-average and range: block sums straight from the input, then down to 1x1.
    gl.UseProgram(reduce_luminance);
    bind_texture(0, input);
    gl.Uniform1i(at(reduce_luminance, "u_input"), 0);
    gl.Uniform2i(at(reduce_luminance, "u_size"), input_width, input_height);
    gl.Uniform1i(at(reduce_luminance, "u_block"), kReductionBlock);
    gl.Uniform1f(at(reduce_luminance, "u_delta"), static_cast<float>(params.delta));
    gl.Uniform1f(at(reduce_luminance, "u_largest_finite"), FLT_MAX);
    draw_into(reduction[0]);
    gl.UseProgram(reduce);
    gl.Uniform1i(at(reduce, "u_stats"), 0);
    gl.Uniform1i(at(reduce, "u_block"), kReductionBlock);
    for (size_t i = 1; i < reduction.size(); ++i) {
      bind_texture(0, reduction[i - 1].texture);
      gl.Uniform2i(at(reduce, "u_size"), reduction[i - 1].width, reduction[i - 1].height);
      draw_into(reduction[i]);
    }

    // Adaptation, on the GPU: reads the previous state, writes the other one.
    const int next = 1 - current_state;
    gl.UseProgram(adaptation);
    bind_texture(0, reduction.back().texture);
    bind_texture(1, state[current_state].texture);
    gl.Uniform1i(at(adaptation, "u_stats"), 0);
    gl.Uniform1i(at(adaptation, "u_previous"), 1);
    gl.Uniform1f(at(adaptation, "u_inverse_count"),
                 static_cast<float>(1.0 / (static_cast<double>(input_width) * input_height)));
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

    // The operator and the output encoding.
    gl.UseProgram(global_operator);
    bind_texture(0, input);
    bind_texture(1, state[current_state].texture);
    const GLuint p = global_operator;
    gl.Uniform1i(at(p, "u_input"), 0);
    gl.Uniform1i(at(p, "u_state"), 1);
    gl.Uniform1f(at(p, "u_key"), static_cast<float>(params.key));
    gl.Uniform1i(at(p, "u_white_mode"), static_cast<int>(params.white.mode));
    gl.Uniform1f(at(p, "u_white"), static_cast<float>(params.white.value));
    gl.Uniform1f(at(p, "u_saturation"), static_cast<float>(params.saturation));
    gl.Uniform1f(at(p, "u_largest_finite"), FLT_MAX);
    gl.Uniform1i(at(p, "u_encoding"), static_cast<int>(encoding));
    gl.Uniform1ui(at(p, "u_seed"), seed);
    draw_into(output);

    float s[4];
    gl.BindFramebuffer(GL_FRAMEBUFFER, state[current_state].framebuffer);
    gl.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, s);
    float r[4];
    gl.BindFramebuffer(GL_FRAMEBUFFER, reduction.back().framebuffer);
    gl.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, r);
    statistics = {std::exp(static_cast<double>(s[3])), s[1], r[2], r[1]};
  }

  void check_error(const char* where) {
    const GLenum e = gl.GetError();
    if (e != GL_NO_ERROR)
      throw GpuError(std::string("GL error 0x") + std::to_string(e) + " " + where);
  }
};

std::unique_ptr<Pipeline> Pipeline::create(ProcLoader loader) {
  auto impl = std::make_unique<Impl>();
  auto get_string = reinterpret_cast<const GLubyte* (*)(GLenum)>(loader("glGetString"));
  const char* version =
      get_string ? reinterpret_cast<const char*>(get_string(GL_VERSION)) : nullptr;
  if (!version) throw GpuError("no current GL context (glGetString(GL_VERSION) gave nothing)");
  impl->gles = std::strncmp(version, "OpenGL ES", 9) == 0;
  const int loaded =
      impl->gles ? gladLoadGLES2Context(&impl->gl, loader) : gladLoadGLContext(&impl->gl, loader);
  const int major = GLAD_VERSION_MAJOR(loaded), minor = GLAD_VERSION_MINOR(loaded);
  const bool new_enough = impl->gles ? major >= 3 : (major > 3 || (major == 3 && minor >= 3));
  if (!loaded || !new_enough) {
    impl->gl = GladGLContext{};
    throw GpuError(std::string("the context is ") + version +
                   "; the pipeline needs OpenGL 3.3 or OpenGL ES 3.0");
  }
  if (impl->gles && !impl->gl.EXT_color_buffer_float) {
    impl->gl = GladGLContext{};
    throw GpuError("OpenGL ES context without GL_EXT_color_buffer_float: no float render targets");
  }
  GladGLContext& gl = impl->gl;
  gl.GetError();  // what the caller left behind is not ours
  const std::string header = version_header(impl->gles);
  impl->reduce_luminance = build_program(gl, header, "reduce_luminance.frag");
  impl->reduce = build_program(gl, header, "reduce.frag");
  impl->adaptation = build_program(gl, header, "adaptation.frag");
  impl->global_operator = build_program(gl, header, "global_operator.frag");
  gl.GenVertexArrays(1, &impl->vao);
  for (Target& t : impl->state) t = impl->make_float_target(1, 1);
  impl->check_error("while building the pipeline");
  return std::unique_ptr<Pipeline>(new Pipeline(std::move(impl)));
}

Pipeline::Pipeline(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Pipeline::~Pipeline() = default;

void Pipeline::set_parameters(const ToneMapParams& params, const AdaptationParams& adaptation) {
  params.validate();
  adaptation.validate();
  if (params.zones != 0)
    throw std::invalid_argument("zones: the GPU pipeline has the global operator only so far");
  impl_->params = params;
  impl_->adaptation_params = adaptation;
}

ImageD Pipeline::process_linear(const Image& image, double dt, bool reset) {
  impl_->prepare(image.width, image.height, GL_RGBA32F);
  impl_->upload(image);
  impl_->run(dt, reset, OutputEncoding::Linear, 0);
  std::vector<float> rgba(image.pixels() * 4);
  impl_->gl.BindFramebuffer(GL_FRAMEBUFFER, impl_->output.framebuffer);
  impl_->gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  impl_->gl.ReadPixels(0, 0, image.width, image.height, GL_RGBA, GL_FLOAT, rgba.data());
  impl_->check_error("while tone-mapping");
  ImageD out(image.width, image.height, image.has_alpha() ? 4 : 3);
  for (size_t i = 0; i < image.pixels(); ++i) {
    for (int c = 0; c < out.channels; ++c) out.pixel(i)[c] = rgba[4 * i + c];
  }
  return out;
}

Image8 Pipeline::process_srgb8(const Image& image, double dt, bool reset, bool dither,
                               unsigned seed) {
  impl_->prepare(image.width, image.height, GL_RGBA8);
  impl_->upload(image);
  impl_->run(dt, reset, dither ? OutputEncoding::SrgbDither : OutputEncoding::Srgb, seed);
  std::vector<unsigned char> rgba(image.pixels() * 4);
  impl_->gl.BindFramebuffer(GL_FRAMEBUFFER, impl_->output.framebuffer);
  impl_->gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  impl_->gl.ReadPixels(0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  impl_->check_error("while tone-mapping");
  Image8 out(image.width, image.height, image.has_alpha() ? 4 : 3);
  for (size_t i = 0; i < image.pixels(); ++i) {
    for (int c = 0; c < out.channels; ++c) out.pixel(i)[c] = rgba[4 * i + c];
  }
  return out;
}

FrameStatistics Pipeline::last_statistics() const {
  return impl_->statistics;
}

}  // namespace tonemap::gpu
