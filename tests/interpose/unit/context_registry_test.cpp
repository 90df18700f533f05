// The context registry (interpose/impl/context.cpp) on its own: records by handle, a handle the
// program reuses, the current record per thread, and the release of a destroyed record by
// exactly one thread: the last to unbind it, or the destroying one when none has it current.
#include <gtest/gtest.h>

#include <atomic>
#include <barrier>
#include <memory>
#include <thread>
#include <vector>

#include "context.hpp"

namespace hdrshim {
namespace {

// A window system that only counts the private contexts it is asked to destroy.
class CountingSystem final : public WindowSystem {
 public:
  std::atomic<int> destroyed{0};
  const char* name() const override { return "counting"; }
  bool create_private(ContextRecord&) override { return false; }
  bool make_private_current(ContextRecord&) override { return false; }
  void make_program_current(ContextRecord&) override {}
  void destroy_private(ContextRecord& c) override {
    EXPECT_NE(c.private_context, nullptr);
    ++destroyed;
  }
  bool drawable_size(ContextRecord&, int&, int&) override { return false; }
  void present(ContextRecord&) override {}
  tonemap::gpu::ProcLoader loader() const override { return nullptr; }
};

// Handles no other test uses: the registry is the process's.
void* new_handle() {
  static std::atomic<std::uintptr_t> next{0x1000};
  return reinterpret_cast<void*>(next += 0x10);
}

int private_dummy;

// A record with a private context for `system` to destroy.
ContextRecord& add_with_private(CountingSystem& system, void* handle) {
  ContextRecord& c = add_context(Api::Glx, handle);
  c.system = &system;
  c.private_context = &private_dummy;
  return c;
}

TEST(ContextRegistry, AddFindRemove) {
  void* h1 = new_handle();
  void* h2 = new_handle();
  ContextRecord& a = add_context(Api::Egl, h1);
  ContextRecord& b = add_context(Api::OSMesa, h2);
  EXPECT_EQ(a.api, Api::Egl);
  EXPECT_EQ(a.handle, h1);
  EXPECT_EQ(b.api, Api::OSMesa);
  EXPECT_EQ(b.number, a.number + 1) << "numbers follow the order of creation";
  EXPECT_EQ(find_context(h1), &a);
  EXPECT_EQ(find_context(h2), &b);
  EXPECT_EQ(find_context(new_handle()), nullptr);
  remove_context(&a);
  EXPECT_EQ(find_context(h1), nullptr);
  EXPECT_EQ(find_context(h2), &b);
  remove_context(&b);
  EXPECT_EQ(find_context(h2), nullptr);
}

// A window system state that says when its record is destroyed.
struct Lifetime final : WindowSystemState {
  explicit Lifetime(bool& gone) : gone_(gone) {}
  ~Lifetime() override { gone_ = true; }
  bool& gone_;
};

ContextRecord& add_watched(void* handle, bool& gone) {
  ContextRecord& c = add_context(Api::Glx, handle);
  c.system_state = std::make_unique<Lifetime>(gone);
  return c;
}

// A handle the program reuses (its context destroyed, a new one at the same address) while
// some thread still has the old record current: the new record is found, the old one lives
// until it is removed itself, and removing either leaves the other alone.
TEST(ContextRegistry, AReusedHandleFindsTheNewRecordAndKeepsTheOld) {
  void* h = new_handle();
  bool old_gone = false, new_gone = false;
  ContextRecord& old_record = add_watched(h, old_gone);
  ContextRecord& new_record = add_watched(h, new_gone);
  ASSERT_NE(&old_record, &new_record);
  EXPECT_EQ(find_context(h), &new_record);
  EXPECT_FALSE(old_gone) << "the old record went when its handle was reused";
  remove_context(&old_record);
  EXPECT_TRUE(old_gone);
  EXPECT_FALSE(new_gone) << "removing the old record removed the new one";
  EXPECT_EQ(find_context(h), &new_record);
  remove_context(&new_record);
  EXPECT_TRUE(new_gone);
  EXPECT_EQ(find_context(h), nullptr);

  // The other order: the new record goes first, the old one is still there to be removed.
  bool first_gone = false, second_gone = false;
  ContextRecord& first = add_watched(h, first_gone);
  ContextRecord& second = add_watched(h, second_gone);
  remove_context(&second);
  EXPECT_TRUE(second_gone);
  EXPECT_FALSE(first_gone);
  EXPECT_EQ(find_context(h), nullptr) << "the record moved aside came back";
  remove_context(&first);
  EXPECT_TRUE(first_gone) << "the record moved aside was never freed";
}

TEST(ContextRegistry, TheCurrentRecordIsPerThread) {
  ContextRecord& a = add_context(Api::Glx, new_handle());
  ContextRecord& b = add_context(Api::Glx, new_handle());
  current_context() = &a;
  std::thread other([&] {
    EXPECT_EQ(current_context(), nullptr) << "a new thread has no current record";
    current_context() = &b;
    EXPECT_EQ(current_context(), &b);
  });
  other.join();
  EXPECT_EQ(current_context(), &a) << "another thread's change reached this one";
  current_context() = nullptr;
  remove_context(&a);
  remove_context(&b);
}

TEST(ContextRegistry, SwitchCurrentCountsTheThreadsARecordIsCurrentOn) {
  ContextRecord& a = add_context(Api::Glx, new_handle());
  ContextRecord& b = add_context(Api::Glx, new_handle());
  EXPECT_EQ(switch_current(&a), nullptr);
  EXPECT_EQ(current_context(), &a);
  EXPECT_EQ(a.bound_threads, 1);
  EXPECT_EQ(switch_current(&a), nullptr);
  EXPECT_EQ(a.bound_threads, 1) << "made current again on the same thread: counted twice";
  std::thread([&] {
    EXPECT_EQ(switch_current(&a), nullptr);
    EXPECT_EQ(a.bound_threads, 2);
    EXPECT_EQ(switch_current(&b), nullptr);  // a stays current on the main thread
    EXPECT_EQ(a.bound_threads, 1);
    EXPECT_EQ(b.bound_threads, 1);
    EXPECT_EQ(switch_current(nullptr), nullptr);
  }).join();
  EXPECT_EQ(b.bound_threads, 0);
  // Not destroyed: unbinding the last thread hands nothing back.
  EXPECT_EQ(switch_current(nullptr), nullptr);
  EXPECT_EQ(a.bound_threads, 0);
  EXPECT_EQ(current_context(), nullptr);
  remove_context(&a);
  remove_context(&b);
}

// The program destroys a context two threads have current: nothing is released until the
// last of them unbinds it, and then once.
TEST(ContextRegistry, SwitchCurrentHandsBackADestroyedRecordToTheLastThreadOnly) {
  ContextRecord& a = add_context(Api::Glx, new_handle());
  EXPECT_EQ(switch_current(&a), nullptr);
  std::atomic<bool> bound{false}, destroyed{false};
  ContextRecord* handed_to_other = &a;
  std::thread other([&] {
    switch_current(&a);
    bound = true;
    while (!destroyed) std::this_thread::yield();
    handed_to_other = switch_current(nullptr);
  });
  while (!bound) std::this_thread::yield();
  a.destroyed = true;
  ContextRecord* handed_here = switch_current(nullptr);  // the other thread still has it
  destroyed = true;
  other.join();
  EXPECT_EQ(handed_here, nullptr);
  EXPECT_EQ(handed_to_other, &a);
  EXPECT_TRUE(claim_release(a));
  EXPECT_FALSE(claim_release(a)) << "released twice";
  remove_context(&a);
}

TEST(ContextRegistry, ClaimReleaseIsTrueForExactlyOneOfManyThreads) {
  for (int round = 0; round < 50; ++round) {
    ContextRecord& a = add_context(Api::Glx, new_handle());
    std::atomic<int> claimed{0};
    std::vector<std::thread> threads;
    std::barrier start(8);
    for (int i = 0; i < 8; ++i)
      threads.emplace_back([&] {
        start.arrive_and_wait();
        if (claim_release(a)) ++claimed;
      });
    for (auto& t : threads) t.join();
    EXPECT_EQ(claimed, 1) << "round " << round;
    remove_context(&a);
  }
}

TEST(ContextRegistry, ForgettingARecordNoThreadHasCurrentReleasesItAtOnce) {
  CountingSystem system;
  void* h = new_handle();
  add_with_private(system, h);
  forget_context(h);
  EXPECT_EQ(system.destroyed, 1);
  EXPECT_EQ(find_context(h), nullptr);
  forget_context(h);  // a second destruction of the same handle: nothing to do
  EXPECT_EQ(system.destroyed, 1);
}

// Eight threads have the record current when the program destroys it: our side stays until
// the last of them makes another record (or none) current, which releases it, once.
TEST(ContextRegistry, TheLastThreadToUnbindADestroyedRecordReleasesIt) {
  for (int round = 0; round < 20; ++round) {
    CountingSystem system;
    void* h = new_handle();
    ContextRecord& a = add_with_private(system, h);
    ContextRecord& elsewhere = add_context(Api::Glx, new_handle());
    constexpr int kThreads = 8;
    std::barrier bound(kThreads + 1), forgotten(kThreads + 1);
    std::vector<std::thread> threads;
    for (int i = 0; i < kThreads; ++i)
      threads.emplace_back([&, i] {
        make_current_record(&a);
        bound.arrive_and_wait();
        forgotten.arrive_and_wait();
        make_current_record(i % 2 ? &elsewhere : nullptr);
        make_current_record(nullptr);
      });
    bound.arrive_and_wait();
    forget_context(h);
    EXPECT_EQ(system.destroyed, 0) << "released while " << kThreads << " threads have it current";
    EXPECT_EQ(find_context(h), &a);
    EXPECT_EQ(a.private_context, &private_dummy);
    forgotten.arrive_and_wait();
    for (auto& t : threads) t.join();
    EXPECT_EQ(system.destroyed, 1) << "round " << round;
    EXPECT_EQ(find_context(h), nullptr);
    EXPECT_EQ(elsewhere.bound_threads, 0);
    remove_context(&elsewhere);
  }
}

// The destroying thread and the threads unbinding race: whichever comes last releases.
TEST(ContextRegistry, ForgettingWhileThreadsUnbindReleasesOnce) {
  for (int round = 0; round < 100; ++round) {
    CountingSystem system;
    void* h = new_handle();
    ContextRecord& a = add_with_private(system, h);
    constexpr int kThreads = 4;
    std::barrier bound(kThreads + 1), go(kThreads + 1);
    std::vector<std::thread> threads;
    for (int i = 0; i < kThreads; ++i)
      threads.emplace_back([&] {
        make_current_record(&a);
        bound.arrive_and_wait();
        go.arrive_and_wait();
        make_current_record(nullptr);
      });
    bound.arrive_and_wait();
    go.arrive_and_wait();
    forget_context(h);
    for (auto& t : threads) t.join();
    EXPECT_EQ(system.destroyed, 1) << "round " << round;
    EXPECT_EQ(find_context(h), nullptr);
  }
}

}  // namespace
}  // namespace hdrshim
