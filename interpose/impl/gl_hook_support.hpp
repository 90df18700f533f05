// What the GL hooks share: whether a call is ours to change, and which real function to call.
#pragma once

#include <atomic>

#include "context.hpp"
#include "real.hpp"

namespace hdrshim {

// This thread's redirected record, or NULL when the call is none of our business.
inline ContextRecord* redirected() {
  ContextRecord* c = current_context();
  return c && c->redirected && !RealCall::active() ? c : nullptr;
}

// Binds no pixel unpack buffer in the program's context while it lives, so that our uploads
// from memory are read from memory (a pointer would be an offset into the program's buffer).
class UnpackBufferOff {
 public:
  explicit UnpackBufferOff(ContextRecord& c) : c_(c) {
    c_.app_gl.GetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &buffer_);
    if (buffer_) c_.app_gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  }
  ~UnpackBufferOff() {
    if (buffer_) c_.app_gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, static_cast<GLuint>(buffer_));
  }
  UnpackBufferOff(const UnpackBufferOff&) = delete;
  UnpackBufferOff& operator=(const UnpackBufferOff&) = delete;

 private:
  ContextRecord& c_;
  GLint buffer_ = 0;
};

}  // namespace hdrshim

// The real entry point: the record's when a tracked context is current (OSMesa and libGL
// can both be loaded), else the process's next definition.
#define GL_REAL(record, member, type, name) \
  ((record) && (record)->app_gl.member ? (record)->app_gl.member : REAL_AS(type, name))

// An extension's entry point (EXT direct state access, robustness): the program's libraries
// need not export it, so the current context's window system is asked, as the program asked
// it. One pointer per window system: OSMesa's and libGL's dispatch differ.
#define GL_EXT_REAL(type, name)                                     \
  ([]() -> type {                                                   \
    static std::atomic<void*> slots[3];                             \
    ::hdrshim::ContextRecord* r = ::hdrshim::current_context();     \
    if (!r || !r->system) return REAL_AS(type, name);               \
    std::atomic<void*>& slot = slots[static_cast<int>(r->api)];     \
    void* p = slot.load(std::memory_order_acquire);                 \
    if (!p) {                                                       \
      p = reinterpret_cast<void*>(r->system->loader()(#name));      \
      if (!p || ::hdrshim::is_front(p)) return REAL_AS(type, name); \
      slot.store(p, std::memory_order_release);                     \
    }                                                               \
    return reinterpret_cast<type>(p);                               \
  }())
