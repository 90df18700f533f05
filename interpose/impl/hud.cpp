#include "hud.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "context.hpp"
#include "hud_font.hpp"
#include "log.hpp"
#include "redirect.hpp"
#include "settings.hpp"
#include "tonemap/gpu.hpp"

namespace hdrshim {

namespace {

constexpr double kPlotSeconds = 5.0;  // the plot's span
constexpr double kMsSeconds = 0.5;    // the milliseconds shown: their mean over this span
constexpr int kColumns = 30;          // the panel's width in characters, whatever it says
constexpr float kPad = 6, kPlotHeight = 40, kLineWidth = 1.5f;

constexpr float kText[4] = {0.95f, 0.95f, 0.95f, 1.0f};
constexpr float kPanel[4] = {0.0f, 0.0f, 0.0f, 0.65f};
constexpr float kPlotBack[4] = {1.0f, 1.0f, 1.0f, 0.10f};
constexpr float kPlotLine[4] = {1.0f, 0.78f, 0.25f, 1.0f};

// Two lines of GLSL each, for OpenGL 3.3 core and OpenGL ES 3.0 alike (the header is added).
constexpr const char* kVertex = R"(
in vec2 position; in vec2 uv; in vec4 colour;
uniform vec2 viewport;
out vec2 v_uv; out vec4 v_colour;
void main() {
  gl_Position = vec4(position.x / viewport.x * 2.0 - 1.0, 1.0 - position.y / viewport.y * 2.0,
                     0.0, 1.0);
  v_uv = uv;
  v_colour = colour;
})";
constexpr const char* kFragment = R"(
in vec2 v_uv; in vec4 v_colour;
uniform sampler2D atlas;
out vec4 fragment;
void main() { fragment = vec4(v_colour.rgb, v_colour.a * texture(atlas, v_uv).r); })";

bool is_gles(const GladGLContext& gl) {
  const char* version = reinterpret_cast<const char*>(gl.GetString(GL_VERSION));
  return version && std::string(version).rfind("OpenGL ES", 0) == 0;
}

GLuint compile(const GladGLContext& gl, GLenum type, const std::string& source) {
  const GLuint shader = gl.CreateShader(type);
  const char* text = source.c_str();
  gl.ShaderSource(shader, 1, &text, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log_text[512] = {};
    gl.GetShaderInfoLog(shader, sizeof log_text, nullptr, log_text);
    gl.DeleteShader(shader);
    throw tonemap::gpu::GpuError(std::string("the HUD's shader does not compile: ") + log_text);
  }
  return shader;
}

// The first frames have no statistics yet (they reach the CPU a frame or two late): 0.
bool plotted(const Hud::Sample& s) {
  return std::isfinite(s.adapted) && s.adapted > 0;
}

std::string fixed(const char* format, double value) {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// The GL state the HUD changes, as it was, put back by the destructor. In the private context
// nothing but the pipeline relies on it, and its passes set what they need: this keeps the
// context as the pipeline left it all the same.
class SavedState {
 public:
  SavedState(const GladGLContext& gl, bool gles) : gl_(gl), gles_(gles) {
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_framebuffer_);
    gl.GetIntegerv(GL_CURRENT_PROGRAM, &program_);
    gl.GetIntegerv(GL_VERTEX_ARRAY_BINDING, &vao_);
    gl.GetIntegerv(GL_ARRAY_BUFFER_BINDING, &array_buffer_);
    gl.GetIntegerv(GL_ACTIVE_TEXTURE, &active_texture_);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.GetIntegerv(GL_TEXTURE_BINDING_2D, &texture_);
    gl.GetIntegerv(GL_SAMPLER_BINDING, &sampler_);
    gl.GetIntegerv(GL_VIEWPORT, viewport_);
    gl.GetIntegerv(GL_BLEND_SRC_RGB, &blend_[0]);
    gl.GetIntegerv(GL_BLEND_DST_RGB, &blend_[1]);
    gl.GetIntegerv(GL_BLEND_SRC_ALPHA, &blend_[2]);
    gl.GetIntegerv(GL_BLEND_DST_ALPHA, &blend_[3]);
    gl.GetIntegerv(GL_BLEND_EQUATION_RGB, &equation_[0]);
    gl.GetIntegerv(GL_BLEND_EQUATION_ALPHA, &equation_[1]);
    for (size_t i = 0; i < std::size(kCapabilities); ++i)
      enabled_[i] = gl.IsEnabled(kCapabilities[i]);
    if (!gles) srgb_ = gl.IsEnabled(GL_FRAMEBUFFER_SRGB);
  }
  ~SavedState() {
    const GladGLContext& gl = gl_;
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_framebuffer_));
    gl.UseProgram(static_cast<GLuint>(program_));
    gl.BindVertexArray(static_cast<GLuint>(vao_));
    gl.BindBuffer(GL_ARRAY_BUFFER, static_cast<GLuint>(array_buffer_));
    gl.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(texture_));
    gl.BindSampler(0, static_cast<GLuint>(sampler_));
    gl.ActiveTexture(static_cast<GLenum>(active_texture_));
    gl.Viewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
    gl.BlendFuncSeparate(blend_[0], blend_[1], blend_[2], blend_[3]);
    gl.BlendEquationSeparate(equation_[0], equation_[1]);
    for (size_t i = 0; i < std::size(kCapabilities); ++i) {
      if (enabled_[i]) {
        gl.Enable(kCapabilities[i]);
      } else {
        gl.Disable(kCapabilities[i]);
      }
    }
    if (!gles_ && srgb_) gl.Enable(GL_FRAMEBUFFER_SRGB);
  }
  SavedState(const SavedState&) = delete;
  SavedState& operator=(const SavedState&) = delete;

 private:
  static constexpr GLenum kCapabilities[] = {GL_BLEND,        GL_DEPTH_TEST, GL_STENCIL_TEST,
                                             GL_SCISSOR_TEST, GL_CULL_FACE,  GL_RASTERIZER_DISCARD};
  const GladGLContext& gl_;
  bool gles_;
  GLint draw_framebuffer_ = 0, program_ = 0, vao_ = 0, array_buffer_ = 0,
        active_texture_ = GL_TEXTURE0, texture_ = 0, sampler_ = 0;
  GLint viewport_[4] = {}, blend_[4] = {}, equation_[2] = {};
  GLboolean enabled_[std::size(kCapabilities)] = {};
  GLboolean srgb_ = GL_FALSE;
};

}  // namespace

Hud::Hud(const GladGLContext& gl) {
  const bool gles = is_gles(gl);
  const std::string header =
      gles ? "#version 300 es\nprecision highp float;\n" : "#version 330 core\n";
  const GLuint vertex = compile(gl, GL_VERTEX_SHADER, header + kVertex);
  GLuint fragment = 0;
  try {
    fragment = compile(gl, GL_FRAGMENT_SHADER, header + kFragment);
  } catch (...) {
    gl.DeleteShader(vertex);
    throw;
  }
  program_ = gl.CreateProgram();
  gl.AttachShader(program_, vertex);
  gl.AttachShader(program_, fragment);
  gl.BindAttribLocation(program_, 0, "position");
  gl.BindAttribLocation(program_, 1, "uv");
  gl.BindAttribLocation(program_, 2, "colour");
  gl.LinkProgram(program_);
  gl.DeleteShader(vertex);
  gl.DeleteShader(fragment);
  GLint linked = GL_FALSE;
  gl.GetProgramiv(program_, GL_LINK_STATUS, &linked);
  if (!linked) throw tonemap::gpu::GpuError("the HUD's program does not link");
  viewport_location_ = gl.GetUniformLocation(program_, "viewport");

  SavedState saved(gl, gles);
  GLint unpack[4] = {};
  gl.GetIntegerv(GL_UNPACK_ALIGNMENT, &unpack[0]);
  gl.GetIntegerv(GL_UNPACK_ROW_LENGTH, &unpack[1]);
  gl.GetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &unpack[2]);
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.PixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  gl.GenTextures(1, &texture_);
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  const hud_font::Metrics& m = hud_font::kMetrics;
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, m.width, m.height, 0, GL_RED, GL_UNSIGNED_BYTE,
                hud_font::kAtlas);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, unpack[0]);
  gl.PixelStorei(GL_UNPACK_ROW_LENGTH, unpack[1]);
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, static_cast<GLuint>(unpack[2]));

  gl.GenVertexArrays(1, &vao_);
  gl.GenBuffers(1, &vbo_);
  gl.BindVertexArray(vao_);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  constexpr GLsizei stride = 8 * sizeof(float);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, nullptr);
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<const void*>(2 * sizeof(float)));
  gl.EnableVertexAttribArray(2);
  gl.VertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<const void*>(4 * sizeof(float)));
  if (gl.GetError() != GL_NO_ERROR) throw tonemap::gpu::GpuError("cannot make the HUD's objects");
}

void Hud::quad(float x0, float y0, float x1, float y1, const float colour[4]) {
  const hud_font::Metrics& m = hud_font::kMetrics;
  const float u = (m.solid_x + 0.5f) / m.width, v = (m.solid_y + 0.5f) / m.height;
  const float corners[6][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}};
  for (const auto& p : corners)
    vertices_.insert(vertices_.end(),
                     {p[0], p[1], u, v, colour[0], colour[1], colour[2], colour[3]});
}

// One line of text from (x, y), the line's top-left corner; glyphs on whole pixels, so that at
// scale 1 each texel lands on one pixel.
void Hud::text(float x, float y, float scale, const std::string& line) {
  const hud_font::Metrics& m = hud_font::kMetrics;
  const float baseline = y + std::round(m.ascent * scale);
  float pen = x;
  for (const char ch : line) {
    const int index = static_cast<unsigned char>(ch) - hud_font::kFirst;
    if (index < 0 || index >= hud_font::kCount) continue;
    const hud_font::Glyph& g = hud_font::kGlyphs[index];
    const float x0 = std::round(pen + g.x_offset * scale),
                y0 = std::round(baseline + g.y_offset * scale);
    const float x1 = x0 + (g.x1 - g.x0) * scale, y1 = y0 + (g.y1 - g.y0) * scale;
    const float u0 = static_cast<float>(g.x0) / m.width, u1 = static_cast<float>(g.x1) / m.width;
    const float v0 = static_cast<float>(g.y0) / m.height, v1 = static_cast<float>(g.y1) / m.height;
    const float corners[6][4] = {{x0, y0, u0, v0}, {x1, y0, u1, v0}, {x1, y1, u1, v1},
                                 {x0, y0, u0, v0}, {x1, y1, u1, v1}, {x0, y1, u0, v1}};
    for (const auto& p : corners)
      vertices_.insert(vertices_.end(),
                       {p[0], p[1], p[2], p[3], kText[0], kText[1], kText[2], kText[3]});
    pen += m.advance * scale;
  }
}

// The adapted luminance of the last kPlotSeconds, newest on the right, on a log scale fitted to
// what it holds (at least half a decade high).
void Hud::plot(float x0, float y0, float x1, float y1, float scale, double now) {
  quad(x0, y0, x1, y1, kPlotBack);
  auto level = [](double adapted) { return std::log10(std::max(adapted, 1e-9)); };
  double lo = INFINITY, hi = -INFINITY;
  for (const Sample& s : samples_) {
    if (!plotted(s)) continue;
    lo = std::min(lo, level(s.adapted));
    hi = std::max(hi, level(s.adapted));
  }
  if (!(hi >= lo)) return;
  const double middle = (lo + hi) / 2, span = std::max(hi - lo, 0.5) * 1.1;
  const float inset = kLineWidth * scale;
  auto point = [&](const Sample& s, float& x, float& y) {
    x = x1 - static_cast<float>((now - s.seconds) / kPlotSeconds) * (x1 - x0);
    const double t = (level(s.adapted) - (middle - span / 2)) / span;
    y = y1 - inset - static_cast<float>(t) * (y1 - y0 - 2 * inset);
  };
  for (size_t i = 1; i < samples_.size(); ++i) {
    if (!plotted(samples_[i - 1]) || !plotted(samples_[i])) continue;
    float ax, ay, bx, by;
    point(samples_[i - 1], ax, ay);
    point(samples_[i], bx, by);
    ax = std::max(ax, x0);
    if (bx <= ax) continue;
    // Each step a horizontal run to the new sample, then the rise or fall to it.
    const float half = inset / 2;
    quad(ax, ay - half, bx, ay + half, kPlotLine);
    quad(bx - half, std::min(ay, by) - half, bx + half, std::max(ay, by) + half, kPlotLine);
  }
}

void Hud::draw(const GladGLContext& gl, const HudSettings& s, const HudReadings& r, int width,
               int height) {
  // A clock that went back (HDRSHIM_DT set or changed by a reload) starts the plot anew.
  if (!samples_.empty() && r.seconds < samples_.back().seconds) samples_.clear();
  samples_.push_back({r.seconds, r.adapted, r.frame_ms});
  while (samples_.size() > 1 && r.seconds - samples_.front().seconds > kPlotSeconds)
    samples_.pop_front();

  std::vector<std::string> lines;
  if (s.operator_line) lines.push_back(r.operator_text);
  if (s.key) lines.push_back("key " + fixed("%.3g", r.key));
  if (s.zones)
    lines.push_back("zones run " + std::to_string(r.zones_run) + " of " +
                    std::to_string(r.zones_max));
  if (s.luminance) {
    lines.push_back("log-average " + fixed("%.3g", r.log_average));
    lines.push_back("adapted     " + fixed("%.3g", r.adapted));
  }
  double lo = INFINITY, hi = -INFINITY;
  for (const Sample& sample : samples_) {
    if (!plotted(sample)) continue;
    lo = std::min(lo, sample.adapted);
    hi = std::max(hi, sample.adapted);
  }
  if (s.plot)
    lines.push_back("adapted, 5 s: " +
                    (hi >= lo ? fixed("%.3g", lo) + " - " + fixed("%.3g", hi) : std::string("-")));
  const size_t text_lines = lines.size();
  if (s.ms) {
    double sum = 0;
    int count = 0;
    for (auto it = samples_.rbegin();
         it != samples_.rend() && r.seconds - it->seconds <= kMsSeconds; ++it, ++count)
      sum += it->frame_ms;
    lines.push_back("shim " + fixed("%.2f", count ? sum / count : r.frame_ms) + " ms/frame");
  }

  const hud_font::Metrics& m = hud_font::kMetrics;
  const float scale = static_cast<float>(s.scale);
  const float pad = std::round(kPad * scale), line = std::round((m.line_height + 2) * scale);
  const float panel_width = 2 * pad + std::ceil(kColumns * m.advance * scale);
  const float plot_height = s.plot ? std::round(kPlotHeight * scale) + pad : 0;
  const float panel_height = 2 * pad + lines.size() * line + plot_height;
  const float margin = pad;
  const bool right = s.corner == HudCorner::TopRight || s.corner == HudCorner::BottomRight;
  const bool bottom = s.corner == HudCorner::BottomLeft || s.corner == HudCorner::BottomRight;
  const float x = right ? std::max(0.0f, width - margin - panel_width) : margin;
  const float y = bottom ? std::max(0.0f, height - margin - panel_height) : margin;

  vertices_.clear();
  quad(x, y, x + panel_width, y + panel_height, kPanel);
  float pen_y = y + pad;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (i == text_lines && s.plot) {
      plot(x + pad, pen_y, x + panel_width - pad, pen_y + plot_height - pad, scale, r.seconds);
      pen_y += plot_height;
    }
    text(x + pad, pen_y, scale, lines[i]);
    pen_y += line;
  }
  if (text_lines == lines.size() && s.plot)
    plot(x + pad, pen_y, x + panel_width - pad, pen_y + plot_height - pad, scale, r.seconds);
  rect_ = {static_cast<int>(x), static_cast<int>(y),
           static_cast<int>(std::ceil(std::min<float>(panel_width, width - x))),
           static_cast<int>(std::ceil(std::min<float>(panel_height, height - y)))};

  const bool gles = is_gles(gl);
  SavedState saved(gl, gles);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  gl.Viewport(0, 0, width, height);
  for (GLenum off :
       {GL_DEPTH_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST, GL_CULL_FACE, GL_RASTERIZER_DISCARD})
    gl.Disable(off);
  if (!gles) gl.Disable(GL_FRAMEBUFFER_SRGB);  // our colours are display values already
  gl.Enable(GL_BLEND);
  gl.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  gl.UseProgram(program_);
  gl.Uniform2f(viewport_location_, static_cast<float>(width), static_cast<float>(height));
  gl.BindVertexArray(vao_);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices_.size() * sizeof(float)),
                vertices_.data(), GL_STREAM_DRAW);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  gl.BindSampler(0, 0);
  gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices_.size() / 8));
  if (gl.GetError() != GL_NO_ERROR) throw tonemap::gpu::GpuError("the HUD's draw failed");
}

bool draw_hud(ContextRecord& c, const Settings& s) {
  if (!s.hud.on || c.hud_failed) return false;
  try {
    if (!c.hud) c.hud = std::make_unique<Hud>(c.private_gl);
    const tonemap::gpu::FrameStatistics statistics = c.pipeline->last_statistics();
    HudReadings r;
    // The adaptation's clock: HDRSHIM_DT's steps where it is fixed, else the wall clock's.
    r.seconds =
        s.fixed_dt
            ? static_cast<double>(c.timing.frames) * *s.fixed_dt
            : std::chrono::duration<double>(c.timing.last_present.time_since_epoch()).count();
    r.operator_text = tone_operator_text(c, s);
    r.key = s.params.key;
    r.zones_run = statistics.zones_run;
    r.zones_max = c.tone_operator == "reinhard" ? s.params.zones : 0;
    r.log_average = statistics.log_average * s.input_scale;
    r.adapted = statistics.key_luminance * s.input_scale;
    r.frame_ms = c.timing.frame_boundary_ms;
    const int width =
        c.size_checks.shown_width > 0 ? c.size_checks.shown_width : c.framebuffer.width();
    const int height =
        c.size_checks.shown_height > 0 ? c.size_checks.shown_height : c.framebuffer.height();
    c.hud->draw(c.private_gl, s.hud, r, width, height);
    c.hud_frame = c.timing.frames;
    return true;
  } catch (const std::exception& e) {
    log_once(LogLevel::Warn, "hud" + std::to_string(c.number),
             "context " + std::to_string(c.number) + ": " + e.what() +
                 "; it runs without the HUD from now on");
    c.hud_failed = true;
    return false;
  }
}

}  // namespace hdrshim
