// The C API of tm.h over the GPU pipeline: one instance per thread, every C++ exception
// turned into a status code and a message.
#include "tonemap/tm.h"

#include <glad/gl.h>

#include <cmath>
#include <memory>
#include <new>
#include <string>
#include <utility>

#include "gpu/gl_loader.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/parameters.hpp"

namespace {

using tonemap::gpu::GpuError;
using tonemap::gpu::load_gl;

struct Instance {
  GladGLContext gl{};
  std::unique_ptr<tonemap::gpu::Pipeline> pipeline;
  int width = 0, height = 0;
  GLuint color = 0, depth_stencil = 0, framebuffer = 0, result = 0, result_framebuffer = 0;
  bool enabled = false;
  GLint saved_draw = 0, saved_read = 0, saved_viewport[4] = {};
  bool adapted = false;
  unsigned long long operator_generation = ~0ull;  // of the operator the pipeline has

  ~Instance() {
    if (!gl.DeleteFramebuffers) return;
    gl.DeleteFramebuffers(1, &framebuffer);
    gl.DeleteFramebuffers(1, &result_framebuffer);
    gl.DeleteRenderbuffers(1, &depth_stencil);
    gl.DeleteTextures(1, &color);
    gl.DeleteTextures(1, &result);
  }
};

struct Settings {
  tonemap::ToneMapParams params;
  tonemap::AdaptationParams adaptation;
  bool fp32 = false;
  // tmSetOperator and its sampled path; `values` holds every operator's parameters given,
  // the chosen one reads its own.
  std::string operator_name = "reinhard";
  tonemap::sampling::SamplingParams sampling;
  int segments = 32;
  tonemap::operators::OperatorValues values;
  // Changes with each change of the above: the pipeline restarts its samples only then.
  unsigned long long operator_generation = 0;

  tonemap::gpu::SampledOperator sampled_operator() const {
    return tonemap::gpu::SampledOperator::named(operator_name, values, sampling, segments);
  }
};

thread_local std::unique_ptr<Instance> instance;
thread_local Settings settings;
thread_local std::string last_error;

TMstatus fail(TMstatus status, const std::string& message) {
  last_error = message;
  return status;
}

template <typename F>
TMstatus guarded(F&& f) {
  try {
    last_error.clear();
    return f();
  } catch (const std::invalid_argument& e) {
    return fail(TM_ERROR_INVALID_VALUE, e.what());
  } catch (const GpuError& e) {
    return fail(TM_ERROR_GL, e.what());
  } catch (const std::bad_alloc&) {
    return fail(TM_ERROR_GL, "out of memory");
  } catch (const std::exception& e) {
    return fail(TM_ERROR_INTERNAL, e.what());
  } catch (...) {
    return fail(TM_ERROR_INTERNAL, "unknown error");
  }
}

TMstatus require_instance() {
  return instance ? TM_OK
                  : fail(TM_ERROR_NOT_INITIALISED, "tmInit has not succeeded on this thread");
}

// Validates a changed copy of the settings before it replaces them.
template <typename F>
TMstatus change(F&& f) {
  return guarded([&] {
    Settings next = settings;
    f(next);
    next.params.validate();
    next.adaptation.validate();
    if (const auto op = next.sampled_operator(); !op.name.empty()) {
      op.validate();
      tonemap::operators::make_operator(op.name, op.values, next.params);
    }
    settings = next;
    return TM_OK;
  });
}

GLuint make_texture(const GladGLContext& gl, GLenum format, int width, int height, GLenum type) {
  GLuint t = 0;
  gl.GenTextures(1, &t);
  gl.BindTexture(GL_TEXTURE_2D, t);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(format), width, height, 0, GL_RGBA, type,
                nullptr);
  return t;
}

// A setter's value checked against its row of the parameter table (tonemap/parameters.hpp),
// with the message hdrtm and the shim give, named by setter and parameter:
// "tmSetKey: key: must be finite; expected a number > 0".
TMstatus invalid(tonemap::ParameterId id, const std::string& problem) {
  const tonemap::Parameter& p = tonemap::parameter(id);
  return fail(TM_ERROR_INVALID_VALUE,
              std::string(p.setter) + ": " + std::string(p.name) + ": " + problem);
}

// A change of the operator or its sampled path.
template <typename F>
TMstatus change_operator(F&& f) {
  return change([&](Settings& s) {
    f(s);
    ++s.operator_generation;
  });
}

TMstatus set_integer(tonemap::ParameterId id, int value, int& (*field)(Settings&)) {
  if (const auto problem = tonemap::check_integer(id, value)) return invalid(id, *problem);
  return change_operator([&](Settings& s) { field(s) = value; });
}

// A word of the table's row, from C.
TMstatus set_word(tonemap::ParameterId id, const char* word,
                  void (*apply)(Settings&, const std::string&)) {
  if (!word)
    return invalid(id, "a null pointer; expected " + tonemap::expected(tonemap::parameter(id)));
  if (const auto problem = tonemap::check(id, word))
    return invalid(id, tonemap::quoted(word) + " is invalid (" + *problem + ")");
  return change_operator([&](Settings& s) { apply(s, word); });
}

TMstatus set_number(tonemap::ParameterId id, double value, double tonemap::ToneMapParams::*field) {
  if (const auto problem = tonemap::check_number(id, value)) return invalid(id, *problem);
  return change([&](Settings& s) { s.params.*field = value; });
}

}  // namespace

extern "C" {

TMstatus tmInit(TMloader loader, int width, int height) {
  return guarded([&] {
    if (!loader) return fail(TM_ERROR_INVALID_VALUE, "tmInit: no loader");
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
      return fail(TM_ERROR_INVALID_VALUE, "tmInit: the size must be 1..16384 a side");
    }
    instance.reset();
    auto next = std::make_unique<Instance>();
    try {
      next->pipeline =
          tonemap::gpu::Pipeline::create(reinterpret_cast<tonemap::gpu::ProcLoader>(loader));
    } catch (const GpuError& e) {
      return fail(TM_ERROR_UNSUPPORTED, e.what());
    }
    GladGLContext& gl = next->gl;
    load_gl(gl, reinterpret_cast<tonemap::gpu::ProcLoader>(loader));  // the pipeline checked it
    GLint texture = 0, renderbuffer = 0, draw = 0, read = 0;
    gl.GetIntegerv(GL_TEXTURE_BINDING_2D, &texture);
    gl.GetIntegerv(GL_RENDERBUFFER_BINDING, &renderbuffer);
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
    gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
    next->width = width;
    next->height = height;
    next->color =
        make_texture(gl, settings.fp32 ? GL_RGBA32F : GL_RGBA16F, width, height, GL_FLOAT);
    next->result = make_texture(gl, GL_RGBA8, width, height, GL_UNSIGNED_BYTE);
    gl.GenRenderbuffers(1, &next->depth_stencil);
    gl.BindRenderbuffer(GL_RENDERBUFFER, next->depth_stencil);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
    gl.GenFramebuffers(1, &next->framebuffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, next->framebuffer);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, next->color, 0);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                               next->depth_stencil);
    const bool complete = gl.CheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    gl.GenFramebuffers(1, &next->result_framebuffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, next->result_framebuffer);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, next->result, 0);
    const bool result_complete =
        gl.CheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    gl.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(texture));
    gl.BindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(renderbuffer));
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw));
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read));
    if (!complete || !result_complete)
      return fail(TM_ERROR_UNSUPPORTED, "tmInit: float render buffers are incomplete");
    instance = std::move(next);
    return TM_OK;
  });
}

void tmShutdown(void) {
  try {
    instance.reset();
  } catch (...) {
  }
}

TMstatus tmEnable(void) {
  if (require_instance() != TM_OK) return TM_ERROR_NOT_INITIALISED;
  Instance& in = *instance;
  if (in.enabled) return fail(TM_ERROR_INVALID_STATE, "tmEnable: already enabled");
  in.gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &in.saved_draw);
  in.gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &in.saved_read);
  in.gl.GetIntegerv(GL_VIEWPORT, in.saved_viewport);
  in.gl.BindFramebuffer(GL_FRAMEBUFFER, in.framebuffer);
  in.gl.Viewport(0, 0, in.width, in.height);
  in.enabled = true;
  last_error.clear();
  return TM_OK;
}

TMstatus tmDisable(void) {
  if (require_instance() != TM_OK) return TM_ERROR_NOT_INITIALISED;
  Instance& in = *instance;
  if (!in.enabled) return fail(TM_ERROR_INVALID_STATE, "tmDisable: not enabled");
  in.gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(in.saved_draw));
  in.gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(in.saved_read));
  in.gl.Viewport(in.saved_viewport[0], in.saved_viewport[1], in.saved_viewport[2],
                 in.saved_viewport[3]);
  in.enabled = false;
  last_error.clear();
  return TM_OK;
}

TMstatus tmCompress(double dt) {
  if (require_instance() != TM_OK) return TM_ERROR_NOT_INITIALISED;
  return guarded([&] {
    Instance& in = *instance;
    in.pipeline->set_parameters(
        settings.params, settings.adaptation,
        settings.fp32 ? tonemap::gpu::Precision::Fp32 : tonemap::gpu::Precision::Fp16);
    if (in.operator_generation != settings.operator_generation) {
      in.pipeline->set_operator(settings.sampled_operator());
      in.operator_generation = settings.operator_generation;
    }
    in.pipeline->process_texture(in.color, in.width, in.height, dt, !in.adapted,
                                 in.result_framebuffer, tonemap::gpu::Encoding::Srgb);
    in.adapted = true;
    return TM_OK;
  });
}

TMstatus tmBind(int unit) {
  if (require_instance() != TM_OK) return TM_ERROR_NOT_INITIALISED;
  Instance& in = *instance;
  GLint units = 0;
  in.gl.GetIntegerv(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS, &units);
  if (unit < 0 || unit >= units)
    return fail(TM_ERROR_INVALID_VALUE, "tmBind: no such texture unit");
  GLint active = 0;
  in.gl.GetIntegerv(GL_ACTIVE_TEXTURE, &active);
  in.gl.ActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
  in.gl.BindTexture(GL_TEXTURE_2D, in.result);
  in.gl.ActiveTexture(static_cast<GLenum>(active));
  last_error.clear();
  return TM_OK;
}

TMstatus tmSetKey(double key) {
  return set_number(tonemap::ParameterId::Key, key, &tonemap::ToneMapParams::key);
}
TMstatus tmSetZones(int zones) {
  const bool automatic = zones == TM_ZONES_AUTO;
  if (const auto problem = tonemap::check_zones(automatic ? tonemap::kMaxZones : zones, automatic))
    return invalid(tonemap::ParameterId::Zones, *problem + " (TM_ZONES_AUTO)");
  return change([&](Settings& s) {
    s.params.auto_zones = automatic;
    s.params.zones = automatic ? tonemap::kMaxZones : zones;
  });
}
TMstatus tmSetEpsilon(double epsilon) {
  return set_number(tonemap::ParameterId::Epsilon, epsilon, &tonemap::ToneMapParams::epsilon);
}
TMstatus tmSetPhi(double phi) {
  return set_number(tonemap::ParameterId::Phi, phi, &tonemap::ToneMapParams::phi);
}
TMstatus tmSetSaturation(double saturation) {
  return set_number(tonemap::ParameterId::Saturation, saturation,
                    &tonemap::ToneMapParams::saturation);
}
TMstatus tmSetTau(double tau_up, double tau_down) {
  for (const auto& [id, value] : {std::pair{tonemap::ParameterId::TauUp, tau_up},
                                  std::pair{tonemap::ParameterId::TauDown, tau_down}}) {
    if (const auto problem = tonemap::check_number(id, value)) return invalid(id, *problem);
  }
  return change([&](Settings& s) {
    s.adaptation.tau_up = tau_up;
    s.adaptation.tau_down = tau_down;
  });
}
TMstatus tmSetWhite(double white) {
  // 0 is Eq. 3's infinite white and a negative value the frame's maximum (tm.h); the rest
  // must be a white point the table accepts.
  const tonemap::White w = white == 0  ? tonemap::White{}
                           : white < 0 ? tonemap::White{tonemap::White::Mode::Max}
                                       : tonemap::White{tonemap::White::Mode::Value, white};
  if (std::isnan(white))
    return invalid(tonemap::ParameterId::White, "not a number; expected 0, < 0 or > 0");
  if (const auto problem = tonemap::check_white(w))
    return invalid(tonemap::ParameterId::White, *problem);
  return change([&](Settings& s) { s.params.white = w; });
}
TMstatus tmSetMaxLift(double max_lift) {
  return set_number(tonemap::ParameterId::MaxLift, max_lift, &tonemap::ToneMapParams::max_lift);
}
TMstatus tmSetGamut(const char* gamut) {
  const tonemap::ParameterId id = tonemap::ParameterId::Gamut;
  if (!gamut)
    return invalid(id, "a null pointer; expected " + tonemap::expected(tonemap::parameter(id)));
  if (const auto problem = tonemap::check(id, gamut))
    return invalid(id, tonemap::quoted(gamut) + " is invalid (" + *problem + ")");
  return change([&](Settings& s) { s.params.gamut = tonemap::parse_gamut(gamut); });
}
TMstatus tmSetPrecision(int fp32) {
  return change([&](Settings& s) { s.fp32 = fp32 != 0; });
}
TMstatus tmSetOperator(const char* name) {
  return set_word(tonemap::ParameterId::Operator, name,
                  [](Settings& s, const std::string& word) { s.operator_name = word; });
}
TMstatus tmSetSampling(const char* strategy) {
  return set_word(tonemap::ParameterId::Sampling, strategy,
                  [](Settings& s, const std::string& word) {
                    s.sampling.strategy = tonemap::sampling::strategy_named(word);
                  });
}
TMstatus tmSetSamples(int samples) {
  return set_integer(tonemap::ParameterId::Samples, samples,
                     [](Settings& s) -> int& { return s.sampling.samples; });
}
TMstatus tmSetSegments(int segments) {
  return set_integer(tonemap::ParameterId::Segments, segments,
                     [](Settings& s) -> int& { return s.segments; });
}
TMstatus tmSetSampleRefresh(double refresh) {
  const auto id = tonemap::ParameterId::SampleRefresh;
  if (const auto problem = tonemap::check_number(id, refresh)) return invalid(id, *problem);
  return change_operator([&](Settings& s) { s.sampling.refresh = refresh; });
}
TMstatus tmSetOperatorParameter(const char* key, double value) {
  const tonemap::OperatorSetting* setting = key ? tonemap::operator_setting_named(key) : nullptr;
  if (!setting || setting->parameter->key != key) {
    return fail(TM_ERROR_INVALID_VALUE,
                std::string("tmSetOperatorParameter: ") +
                    (key ? tonemap::quoted(key) : std::string("a null pointer")) +
                    " is no operator's parameter (docs/parameters.md: drago03-bias, ...)");
  }
  if (const auto problem = tonemap::check_operator_value(*setting, value)) {
    return fail(TM_ERROR_INVALID_VALUE,
                "tmSetOperatorParameter: " + std::string(key) + ": " + *problem);
  }
  return change_operator([&](Settings& s) { s.values[std::string(key)] = value; });
}
const char* tmGetOperator(void) {
  return settings.operator_name.c_str();
}
double tmGetKey(void) {
  return settings.params.key;
}
int tmGetZones(void) {
  return settings.params.auto_zones ? TM_ZONES_AUTO : settings.params.zones;
}
double tmGetEpsilon(void) {
  return settings.params.epsilon;
}
double tmGetPhi(void) {
  return settings.params.phi;
}
double tmGetSaturation(void) {
  return settings.params.saturation;
}

TMstatus tmGetStatistics(TMstatistics* statistics) {
  if (!statistics) return fail(TM_ERROR_INVALID_VALUE, "tmGetStatistics: null pointer");
  if (require_instance() != TM_OK) return TM_ERROR_NOT_INITIALISED;
  const tonemap::gpu::FrameStatistics s = instance->pipeline->last_statistics();
  *statistics = {s.log_average,
                 s.key_luminance,
                 s.max_luminance,
                 s.min_luminance,
                 s.sanitized.nan,
                 s.sanitized.positive_infinity,
                 s.sanitized.negative_infinity,
                 s.sanitized.negative};
  return TM_OK;
}

const char* tmGetErrorMessage(void) {
  return last_error.c_str();
}

}  // extern "C"
