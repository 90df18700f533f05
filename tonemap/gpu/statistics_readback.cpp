#include "gpu/statistics_readback.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tonemap::gpu {

namespace {

// A slot: the state texel, the log-average texel (4 floats each), the counts (4 uints).
constexpr GLsizeiptr kBytes = 8 * sizeof(float) + 4 * sizeof(GLuint);

}  // namespace

StatisticsReadback::~StatisticsReadback() {
  if (!gl_.DeleteBuffers) return;
  for (Slot& slot : slots_) {
    if (slot.fence) gl_.DeleteSync(slot.fence);
    gl_.DeleteBuffers(1, &slot.buffer);
    slot.queries.release(gl_);
  }
}

OcclusionQueries& StatisticsReadback::start_frame() {
  Slot& slot = slots_[next_];
  if (slot.fence) collect(slot, true);
  return slot.queries;
}

void StatisticsReadback::queue(const Target& state, const Target& result, Work work) {
  Slot& slot = slots_[next_];
  next_ = 1 - next_;
  slot.work = std::move(work);
  bind_pack_buffer(gl_, slot.buffer, kBytes);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, state.framebuffer);
  gl_.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, nullptr);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, result.framebuffer);
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl_.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, reinterpret_cast<void*>(4 * sizeof(float)));
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT1);
  gl_.ReadPixels(0, 0, 1, 1, GL_RGBA_INTEGER, GL_UNSIGNED_INT,
                 reinterpret_cast<void*>(8 * sizeof(float)));
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  slot.fence = gl_.FenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
}

// Reads a slot whose fence has passed (or, with `wait`, once it passes) into `latest_`.
bool StatisticsReadback::collect(Slot& slot, bool wait) {
  if (!slot.fence) return false;
  const GLenum status = gl_.ClientWaitSync(slot.fence, wait ? GL_SYNC_FLUSH_COMMANDS_BIT : 0,
                                           wait ? GL_TIMEOUT_IGNORED : 0);
  if (status != GL_ALREADY_SIGNALED && status != GL_CONDITION_SATISFIED) return false;
  gl_.DeleteSync(slot.fence);
  slot.fence = nullptr;
  gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, slot.buffer);
  const void* mapped = gl_.MapBufferRange(GL_PIXEL_PACK_BUFFER, 0, kBytes, GL_MAP_READ_BIT);
  if (mapped) {
    float v[8];
    GLuint counts[4];
    std::memcpy(v, mapped, sizeof(v));
    std::memcpy(counts, static_cast<const char*>(mapped) + sizeof(v), sizeof(counts));
    gl_.UnmapBuffer(GL_PIXEL_PACK_BUFFER);
    latest_ = {std::exp(static_cast<double>(v[3])),
               v[1],
               v[6],
               v[5],
               {counts[0], counts[1], counts[2], counts[3]}};
    collect_work(slot);
  }
  gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  return mapped != nullptr;
}

// Which regions ran, from the slot's occlusion queries (done: the fence has passed): query 0
// counts unsettled blocks and opens region 0 (scales 0 and 1), query j counts the pixels
// still open after step j - 1 and opens region j.
void StatisticsReadback::collect_work(const Slot& slot) {
  const Work& work = slot.work;
  const int used = slot.queries.used();
  std::vector<GLuint> results(used, 1);
  for (int j = 0; j < used; ++j)
    gl_.GetQueryObjectuiv(slot.queries[j], GL_QUERY_RESULT, &results[j]);
  int passes = work.pass_counts.empty() ? 0 : work.pass_counts[0];
  int zones = work.zones;
  if (used > 0) {
    int regions = 0;
    while (regions < used && (!passes_.conditional || results[regions] > 0)) ++regions;
    for (int r = 0; r < regions && r + 1 < static_cast<int>(work.pass_counts.size()); ++r)
      passes += work.pass_counts[r + 1];
    // Region 0 computes scales 0 and 1 (one with Z = 1), region j >= 1 scale j + 1, the last
    // region only the closing selection.
    zones = regions == 0 ? 0 : work.stepwise ? std::min(work.zones, regions + 1) : work.zones;
    zones_run_ = zones;
  } else {
    for (size_t r = 1; r < work.pass_counts.size(); ++r) passes += work.pass_counts[r];
  }
  latest_.zones_run = zones;
  latest_.passes = passes;
  latest_.blocks = used > 0 ? work.blocks : 0;
  latest_.unsettled_blocks = used == 0 ? 0 : passes_.gles ? -1 : static_cast<long long>(results[0]);
}

void StatisticsReadback::poll() {
  for (int i = 0; i < 2; ++i) collect(slots_[(next_ + i) % 2], false);
}

void StatisticsReadback::wait() {
  collect(slots_[1 - next_], true);
}

void StatisticsReadback::release_queries() {
  for (Slot& slot : slots_) {
    if (slot.queries.empty()) continue;
    if (slot.fence) collect(slot, true);
    slot.queries.release(gl_);
  }
}

}  // namespace tonemap::gpu
