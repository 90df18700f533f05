// Timing the pipeline as the shim runs it, honestly on any driver: a frame from an RGBA16F
// texture (what the shim redirects a program's window into) to an RGBA8 framebuffer (the
// window), and the unit every cost figure is given in, one full-screen copy of that texture
// into that framebuffer by a texelFetch pass. Both by the wall clock, each bounded by a
// glFinish before and after (a deferred renderer runs batched passes only when flushed, and
// drops the earlier of two passes that cover the same tiles), and interleaved in one run, so
// that the machine's state is the same for both (docs/gpu.md, "Measuring").
#pragma once

#include <memory>
#include <vector>

#include "tonemap/gpu.hpp"
#include "tonemap/raster.hpp"

namespace tonemap::gpu {

class FrameBench {
 public:
  // In the current context: uploads `frame` (RGB[A], as linear or already sRGB-encoded
  // values: the pipeline's set_input_encoding says which) into an RGBA16F texture.
  FrameBench(ProcLoader loader, const Image& frame);
  ~FrameBench();
  FrameBench(const FrameBench&) = delete;
  FrameBench& operator=(const FrameBench&) = delete;

  // One copy pass, milliseconds.
  double copy_ms();
  // One frame of `pipeline` (parameters set by the caller) from the texture into the
  // framebuffer, milliseconds; dithered 8-bit sRGB by default, as the shim writes it.
  double frame_ms(Pipeline& pipeline, double dt, bool reset,
                  Encoding encoding = Encoding::SrgbDither);

  struct Times {
    double frame_ms = 0, copy_ms = 0;  // medians
    std::vector<double> frames, copies;
    double copies_per_frame() const { return frame_ms / copy_ms; }
    // The same in the process's CPU time (the driver's threads included, on a CPU
    // rasteriser), which other processes on the machine disturb less than the wall clock.
    double frame_cpu_ms = 0, copy_cpu_ms = 0;
  };
  // `warm_up` untimed frames (the first compiles, Auto paths time themselves), then `n` frames
  // and `n` copies, alternating.
  Times measure(Pipeline& pipeline, int n, int warm_up = 2,
                Encoding encoding = Encoding::SrgbDither);

  int width() const;
  int height() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tonemap::gpu
