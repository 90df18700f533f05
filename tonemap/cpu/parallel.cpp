#include "cpu/parallel.hpp"

#include <sched.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace tonemap::cpu {

namespace {

int available_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// One pool for the process, of a thread per core but the caller's, made when first used.
class Pool {
 public:
  Pool() {
    const int workers = available_cores() - 1;
    for (int i = 0; i < workers; ++i) threads_.emplace_back([this, i] { work(i + 1); });
  }
  ~Pool() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
      ++generation_;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  int size() const { return static_cast<int>(threads_.size()) + 1; }

  void run(int tasks, int threads, const std::function<void(int, int)>& task) {
    std::lock_guard turn(turn_);  // one job at a time
    {
      std::lock_guard lock(mutex_);
      task_ = &task;
      tasks_ = tasks;
      next_.store(0);
      helpers_ = std::min(threads, size()) - 1;
      busy_ = helpers_;
      ++generation_;
    }
    wake_.notify_all();
    drain(0);
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return busy_ == 0; });
    task_ = nullptr;
  }

 private:
  void drain(int thread) {
    for (int i = next_.fetch_add(1); i < tasks_; i = next_.fetch_add(1)) (*task_)(i, thread);
  }

  void work(int thread) {
    unsigned long seen = 0;
    for (;;) {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return generation_ != seen; });
      seen = generation_;
      if (stopping_) return;
      if (thread > helpers_) continue;  // not asked this time
      lock.unlock();
      drain(thread);
      lock.lock();
      if (--busy_ == 0) done_.notify_one();
    }
  }

  std::vector<std::thread> threads_;
  std::mutex turn_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  unsigned long generation_ = 0;
  bool stopping_ = false;
  const std::function<void(int, int)>* task_ = nullptr;
  int tasks_ = 0, helpers_ = 0, busy_ = 0;
  std::atomic<int> next_{0};
};

Pool& pool() {
  static Pool shared;
  return shared;
}

}  // namespace

int thread_count(const Options& options) {
  static const int cores = available_cores();
  return options.threads > 0 ? options.threads : cores;
}

void run_tasks(int tasks, const Options& options, const std::function<void(int, int)>& task) {
  const int threads = std::min(thread_count(options), tasks);
  if (threads <= 1) {
    for (int i = 0; i < tasks; ++i) task(i, 0);
    return;
  }
  pool().run(tasks, threads, task);
}

}  // namespace tonemap::cpu
