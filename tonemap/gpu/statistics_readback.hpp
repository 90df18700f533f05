// A frame's statistics back on the CPU without stalling: each frame packs its adapted state
// and its log-average stage's 1x1 result into a pixel-pack buffer and fences it; a later frame
// maps the buffer once the fence has passed. The frame's occlusion queries (zones = auto)
// travel with it and say how much of the local operator ran.
#pragma once

#include <glad/gl.h>

#include <vector>

#include "gpu/passes.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

class StatisticsReadback {
 public:
  explicit StatisticsReadback(Passes& passes) : passes_(passes), gl_(passes.gl) {}
  ~StatisticsReadback();
  StatisticsReadback(const StatisticsReadback&) = delete;
  StatisticsReadback& operator=(const StatisticsReadback&) = delete;

  // The occlusion queries of the frame about to run: a frame still in the slot (two behind)
  // is read first.
  OcclusionQueries& start_frame();
  // What the frame ran, for reading its queries later.
  struct Work {
    std::vector<int> pass_counts;  // Passes::counts()
    int zones = 0;
    long long blocks = 0;
    bool stepwise = false;
  };
  // Queues the frame's state (1x1: l, exp(l), max Lw, target) and log-average result (1x1
  // stats and counts).
  void queue(const Target& state, const Target& result, Work work);
  // The newest statistics that have arrived without waiting; or, waiting, the frame queued
  // last (for callers that read the image back anyway).
  void poll();
  void wait();
  // The occlusion queries are zones = auto's: read what still uses them, then free them.
  void release_queries();

  const FrameStatistics& latest() const { return latest_; }
  // zones = auto: the scales the newest frame read ran (-1 before any).
  int zones_run() const { return zones_run_; }

 private:
  struct Slot {
    GLuint buffer = 0;
    GLsync fence = nullptr;
    OcclusionQueries queries;
    Work work;
  };
  bool collect(Slot& slot, bool wait);
  void collect_work(const Slot& slot);

  Passes& passes_;
  const GladGLContext& gl_;
  Slot slots_[2];
  int next_ = 0;
  FrameStatistics latest_;
  int zones_run_ = -1;
};

}  // namespace tonemap::gpu
