// The real window-system functions, as the program would have reached them without us:
// resolved once each through the front library (the program's dlopen()ed libraries first,
// then the next definition after us), then the already-loaded libGL/libEGL/libOSMesa/libX11,
// then the API's own GetProcAddress. A function that cannot be found is NULL and never called.
#pragma once

#include <atomic>
#include <type_traits>

#include <glad/gl.h>  // before hooks.h: it stands in for GL/gl.h

#include "hooks.h"

namespace hdrshim {

void set_front(const hdrshim_front* front);
// Whether `address` is one of the front library's exports (another interposer handed it back).
bool is_front(const void* address);
void* find_real(const char* name);

// A thread-local depth: while we call into the real window system, hooked names reached
// from inside it (a driver calling glFlush, say) go straight through.
struct RealCall {
  RealCall();
  ~RealCall();
  static bool active();
};

template <typename F>
F real_function(std::atomic<void*>& slot, const char* name) {
  void* p = slot.load(std::memory_order_acquire);
  if (!p) {
    p = find_real(name);
    if (p) slot.store(p, std::memory_order_release);
  }
  return reinterpret_cast<F>(p);
}

// A real function that may be missing: calling a missing one does nothing and returns a
// zero value (False, NULL, EGL_FALSE), as the process without it would not have got further.
template <typename F>
struct SafeReal;
template <typename R, typename... Args>
struct SafeReal<R (*)(Args...)> {
  R (*function)(Args...) = nullptr;
  explicit operator bool() const { return function != nullptr; }
  R operator()(Args... args) const {
    if (function) return function(args...);
    if constexpr (!std::is_void_v<R>) return R{};
  }
};

}  // namespace hdrshim

// REAL(glXSwapBuffers) is the real function, typed as declared; missing, calls are no-ops.
#define REAL(name)                                                 \
  ([]() {                                                          \
    static std::atomic<void*> slot{nullptr};                       \
    return ::hdrshim::SafeReal<decltype(&::name)>{                 \
        ::hdrshim::real_function<decltype(&::name)>(slot, #name)}; \
  }())
// For functions the system headers do not declare: REAL_AS(type, name).
#define REAL_AS(type, name)                             \
  ([]() {                                               \
    static std::atomic<void*> slot{nullptr};            \
    return ::hdrshim::real_function<type>(slot, #name); \
  }())
