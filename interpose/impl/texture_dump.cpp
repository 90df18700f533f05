#include "texture_dump.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_set>

#include "log.hpp"
#include "tonemap/io.hpp"

namespace hdrshim {

namespace {

// What the queue may hold at once: a game's level load uploads far more than this within
// seconds, and the worker (PNG encoding, about 100 MB/s) would otherwise let memory grow.
constexpr size_t kBudgetBytes = size_t{256} << 20;
// Buffers kept for reuse once written (below).
constexpr size_t kSpareBytes = size_t{64} << 20;

struct Job {
  std::uint64_t hash;
  TextureUpload shape;  // pixels unused
  std::vector<unsigned char> bytes;
};

class DumpQueue {
 public:
  ~DumpQueue() {  // at exit: what is queued is written, then the worker ends
    if (!worker_) return;
    if (getpid() != owner_) {  // a forked child: the worker is the parent's, not to be joined
      (void)worker_.release();
      return;
    }
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    ready_.notify_one();
    worker_->join();
  }

  void add(const std::string& dir, std::uint64_t hash, const TextureUpload& upload) {
    // A forked child (without exec) dumps nothing: the parent's worker and lock are not its own.
    if (owner_ != 0 && getpid() != owner_) return;
    const size_t size = packed_size(upload);
    const std::lock_guard lock(mutex_);
    if (stop_ || seen_.contains(hash)) return;
    if (queued_bytes_ + size > kBudgetBytes) {
      log_once(LogLevel::Warn, "texture-dump-budget",
               "HDRSHIM_TEXTURE_DUMP: more than 256 MiB of textures wait to be written; uploads "
               "beyond that are not dumped until the queue drains");
      return;
    }
    if (!worker_) {
      dir_ = dir;
      try {
        owner_ = getpid();
        worker_ = std::make_unique<std::thread>([this] { run(); });
      } catch (const std::exception& e) {
        stop_ = true;
        log_once(LogLevel::Warn, "texture-dump-thread",
                 std::string("HDRSHIM_TEXTURE_DUMP: cannot start the writer (") + e.what() +
                     "); no textures are dumped");
        return;
      }
    }
    Job job{hash, upload, spare(size)};
    job.bytes.resize(size);
    copy_packed_bytes(upload, job.bytes.data());
    job.shape.pixels = nullptr;
    seen_.insert(hash);
    queued_bytes_ += size;
    jobs_.push_back(std::move(job));
    ready_.notify_one();
  }

 private:
  void run() {
    // The lowest priority (Linux's nice is per thread): encoding PNGs must not take a core's
    // time from the program's threads when the machine has none to spare.
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 19);
    std::unique_lock lock(mutex_);
    for (;;) {
      ready_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping, all written
      Job job = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      write(job);
      lock.lock();
      queued_bytes_ -= job.bytes.size();
      if (spare_bytes_ + job.bytes.capacity() <= kSpareBytes) {
        spare_bytes_ += job.bytes.capacity();
        job.bytes.clear();
        spares_.push_back(std::move(job.bytes));
      }
    }
  }

  // A buffer for `size` bytes, empty: one the writer is done with where one is large enough.
  // Fresh memory is the copy's main cost (the kernel makes each page on first touch: on the
  // virtual machine of docs/shim.md's numbers, most of a dump's cost in a burst of uploads,
  // where the writer has returned none yet).
  std::vector<unsigned char> spare(size_t size) {
    for (auto it = spares_.begin(); it != spares_.end(); ++it) {
      if (it->capacity() < size) continue;
      std::vector<unsigned char> out = std::move(*it);
      spares_.erase(it);
      spare_bytes_ -= out.capacity();
      return out;
    }
    std::vector<unsigned char> out;
    out.reserve(size);
    return out;
  }

  void write(const Job& job) {
    const std::filesystem::path path = std::filesystem::path(dir_) / (hash_name(job.hash) + ".png");
    std::string why;
    std::vector<unsigned char> rgba;
    try {
      std::error_code ignored;
      if (std::filesystem::exists(path, ignored)) return;  // from an earlier run
      if (!decode_rgba8(job.shape, job.bytes.data(), job.bytes.size(), rgba, why)) {
        log_once(LogLevel::Info, "texture-dump-format " + why,
                 "HDRSHIM_TEXTURE_DUMP: textures of " + why + " are not dumped");
        return;
      }
      std::filesystem::create_directories(dir_);
      tonemap::Image8 image(job.shape.width, job.shape.height, 4);
      image.data = std::move(rgba);
      tonemap::write_png(path.string(), image);
    } catch (const std::exception& e) {
      log_once(LogLevel::Warn, "texture-dump-io",
               std::string("HDRSHIM_TEXTURE_DUMP: ") + e.what() +
                   "; this and later failures to write are not reported again");
    }
  }

  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Job> jobs_;
  std::unordered_set<std::uint64_t> seen_;
  std::deque<std::vector<unsigned char>> spares_;
  size_t spare_bytes_ = 0;
  size_t queued_bytes_ = 0;
  bool stop_ = false;
  std::string dir_;
  std::atomic<pid_t> owner_{0};  // the process that started the worker
  std::unique_ptr<std::thread> worker_;
};

DumpQueue& queue() {
  static DumpQueue q;
  return q;
}

}  // namespace

void dump_texture(const std::string& dir, std::uint64_t hash, const TextureUpload& upload) {
  try {
    queue().add(dir, hash, upload);
  } catch (const std::exception& e) {  // out of memory for the copy
    log_once(LogLevel::Warn, "texture-dump-memory",
             std::string("HDRSHIM_TEXTURE_DUMP: ") + e.what() + "; a texture was not dumped");
  }
}

}  // namespace hdrshim
