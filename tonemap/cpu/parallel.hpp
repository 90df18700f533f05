// Work split over every core: a small pool of threads that wait without spinning for long, so
// that on a machine shared with other work a waiting thread does not take a core from the
// one doing the work (OpenMP's default, spinning for up to milliseconds between regions, made
// the fast path slower on two threads than on one on the 2-core machine of docs/hdrtm.md).
//
// Tasks are claimed one at a time, in any order and by any thread; each writes only its own
// outputs and every reduction is made per task, then summed in task order: results never
// depend on the number of threads or the schedule. A task must not throw (nothing could
// catch it on a worker): buffers are allocated before the tasks run.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "tonemap/cpu.hpp"

namespace tonemap::cpu {

// The threads a call with these options uses: options.threads, or every core the process may
// run on (its CPU affinity, so taskset and cpusets are honoured).
int thread_count(const Options& options);

// Runs task(i, thread) for every i in [0, tasks) on up to thread_count(options) threads, the
// caller's among them; `thread` (0 .. threads - 1) names the thread running it, for its
// scratch. Returns when every task has run. Calls from several threads take turns.
void run_tasks(int tasks, const Options& options, const std::function<void(int, int)>& task);

// body(y) for y in [0, rows).
template <typename Body>
void parallel_rows(int rows, const Options& options, const Body& body) {
  run_tasks(rows, options, [&](int y, int) { body(y); });
}

// body(y, scratch) for y in [0, rows), `scratch` the running thread's own `floats` floats.
template <typename Body>
void parallel_rows_with_scratch(int rows, size_t floats, const Options& options, const Body& body) {
  std::vector<std::vector<float>> scratch(thread_count(options));
  for (std::vector<float>& s : scratch) s.resize(floats);
  run_tasks(rows, options, [&](int y, int thread) { body(y, scratch[thread].data()); });
}

}  // namespace tonemap::cpu
