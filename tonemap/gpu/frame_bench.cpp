#include "tonemap/frame_bench.hpp"

#include <glad/gl.h>

#include <time.h>

#include <algorithm>
#include <vector>

#include "gpu/gl_loader.hpp"
#include "gpu/program.hpp"
#include "gpu/stage_timer.hpp"
#include "gpu/state_guard.hpp"
#include "gpu/targets.hpp"

namespace tonemap::gpu {

struct FrameBench::Impl {
  GladGLContext gl{};
  bool gles = false;
  GLuint vao = 0, copy = 0, source = 0;
  Target target;
  int width = 0, height = 0;

  ~Impl() {
    if (!gl.DeleteProgram) return;
    release(gl, target);
    gl.DeleteTextures(1, &source);
    gl.DeleteProgram(copy);
    gl.DeleteVertexArrays(1, &vao);
  }
};

namespace {

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

FrameBench::FrameBench(ProcLoader loader, const Image& frame) : impl_(std::make_unique<Impl>()) {
  Impl& b = *impl_;
  b.gles = load_gl(b.gl, loader);
  const StateGuard guard(b.gl, b.gles);
  b.width = frame.width;
  b.height = frame.height;
  std::vector<float> rgba(frame.pixels() * 4, 1.0f);
  for (size_t i = 0; i < frame.pixels(); ++i) {
    for (int c = 0; c < std::min(frame.channels, 4); ++c) rgba[4 * i + c] = frame.pixel(i)[c];
  }
  b.source = make_texture(b.gl, frame.width, frame.height, GL_RGBA16F, GL_RGBA, GL_FLOAT);
  b.gl.BindTexture(GL_TEXTURE_2D, b.source);
  b.gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  b.gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, frame.width, frame.height, GL_RGBA, GL_FLOAT,
                     rgba.data());
  b.target = make_target(b.gl, frame.width, frame.height, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE);
  b.copy = build_program(b.gl, version_header(b.gles), "copy.frag");
  b.gl.GenVertexArrays(1, &b.vao);
}

FrameBench::~FrameBench() = default;

int FrameBench::width() const {
  return impl_->width;
}
int FrameBench::height() const {
  return impl_->height;
}

double FrameBench::copy_ms() {
  Impl& b = *impl_;
  const StateGuard guard(b.gl, b.gles);
  b.gl.BindVertexArray(b.vao);
  b.gl.UseProgram(b.copy);
  b.gl.ActiveTexture(GL_TEXTURE0);
  b.gl.BindTexture(GL_TEXTURE_2D, b.source);
  b.gl.Uniform1i(b.gl.GetUniformLocation(b.copy, "u_source"), 0);
  b.gl.BindFramebuffer(GL_FRAMEBUFFER, b.target.framebuffer);
  b.gl.Viewport(0, 0, b.width, b.height);
  return finished_ms(b.gl, [&] { b.gl.DrawArrays(GL_TRIANGLES, 0, 3); });
}

double FrameBench::frame_ms(Pipeline& pipeline, double dt, bool reset, Encoding encoding) {
  Impl& b = *impl_;
  return finished_ms(b.gl, [&] {
    pipeline.process_texture(b.source, b.width, b.height, dt, reset, b.target.framebuffer,
                             encoding);
  });
}

FrameBench::Times FrameBench::measure(Pipeline& pipeline, int n, int warm_up, Encoding encoding) {
  for (int i = 0; i < warm_up; ++i) frame_ms(pipeline, 1.0 / 60, i == 0, encoding);
  copy_ms();
  Times t;
  std::vector<double> frame_cpu, copy_cpu;
  for (int i = 0; i < n; ++i) {
    double start = cpu_ms();
    t.frames.push_back(frame_ms(pipeline, 1.0 / 60, false, encoding));
    frame_cpu.push_back(cpu_ms() - start);
    start = cpu_ms();
    t.copies.push_back(copy_ms());
    copy_cpu.push_back(cpu_ms() - start);
  }
  t.frame_cpu_ms = median(frame_cpu);
  t.copy_cpu_ms = median(copy_cpu);
  t.frame_ms = median(t.frames);
  t.copy_ms = median(t.copies);
  return t;
}

}  // namespace tonemap::gpu
