// OSMesa: no window and no swap. A frame ends at glFinish (HDRSHIM_OSMESA_FRAME adds glFlush
// and re-MakeCurrent); the tone-mapped frame is in the program's own buffer before that call
// returns, written by a private GL 3.3 core context made current on the same buffer.
#include <cstdint>
#include <memory>

#include "context.hpp"
#include "hooks_internal.hpp"
#include "log.hpp"
#include "real.hpp"
#include "redirect.hpp"
#include "settings.hpp"

namespace hdrshim {

namespace {

tonemap::gpu::ProcAddress osmesa_loader(const char* name) {
  auto get = REAL(OSMesaGetProcAddress);
  return get ? reinterpret_cast<tonemap::gpu::ProcAddress>(get(name)) : nullptr;
}

// What OSMesa keeps of a context: its pixel format and the program's buffer it is current on.
struct OsmesaState final : WindowSystemState {
  GLenum format = 0;  // OSMESA_RGBA, ...
  void* buffer = nullptr;
  GLenum buffer_type = 0;
  int width = 0, height = 0;
};

OsmesaState& osmesa(ContextRecord& c) {
  return static_cast<OsmesaState&>(*c.system_state);  // OSMesa records are made with one
}

class OsmesaSystem final : public WindowSystem {
 public:
  const char* name() const override { return "OSMesa"; }

  bool create_private(ContextRecord& c) override {
    auto create = REAL(OSMesaCreateContextAttribs);
    if (!create) return false;
    const int attributes[] = {OSMESA_FORMAT,
                              static_cast<int>(osmesa(c).format),
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    const RealCall real;
    OSMesaContext context = create(attributes, static_cast<OSMesaContext>(c.handle));
    if (!context) return false;
    c.private_context = context;
    return true;
  }

  bool make_private_current(ContextRecord& c) override {
    GLint y_up = 1;
    if (auto get = REAL(OSMesaGetIntegerv)) get(OSMESA_Y_UP, &y_up);
    const OsmesaState& o = osmesa(c);
    const RealCall real;
    if (!REAL(OSMesaMakeCurrent)(static_cast<OSMesaContext>(c.private_context), o.buffer,
                                 o.buffer_type, o.width, o.height))
      return false;
    if (auto store = REAL(OSMesaPixelStore)) store(OSMESA_Y_UP, y_up);  // rows as the program's
    return true;
  }

  void make_program_current(ContextRecord& c) override {
    const OsmesaState& o = osmesa(c);
    const RealCall real;
    REAL(OSMesaMakeCurrent)
    (static_cast<OSMesaContext>(c.handle), o.buffer, o.buffer_type, o.width, o.height);
  }

  void destroy_private(ContextRecord& c) override {
    const RealCall real;
    REAL(OSMesaDestroyContext)(static_cast<OSMesaContext>(c.private_context));
  }

  bool drawable_size(ContextRecord& c, int& width, int& height) override {
    const OsmesaState& o = osmesa(c);
    width = o.width;
    height = o.height;
    return o.buffer != nullptr;
  }

  // Mesa copies a context's window-system buffer into the program's memory at glFinish only
  // while that buffer is bound for drawing; the pipeline puts back the framebuffer it found
  // bound, which need not be it. Without this the program's buffer stayed black unless
  // statistics or captures were on (their stage timing finished with it bound).
  void present(ContextRecord& c) override {
    c.private_gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    c.private_gl.Finish();
  }

  // No swap: glFinish ends a frame, and glFlush where HDRSHIM_OSMESA_FRAME says so. The
  // buffer is never a window's front buffer.
  FlushEnds flush_ends(bool finish) const override {
    const OsmesaTriggers& t = settings().osmesa;
    return (finish ? t.finish : t.flush) ? FlushEnds::Frame : FlushEnds::Nothing;
  }

  tonemap::gpu::ProcLoader loader() const override { return osmesa_loader; }
};

OsmesaSystem& osmesa_system() {
  static auto* system = new OsmesaSystem();
  return *system;
}

OSMesaContext record(OSMesaContext context, GLenum format, int depth, int stencil) {
  if (!context || RealCall::active()) return context;
  auto state = std::make_unique<OsmesaState>();
  state->format = format;
  ContextRecord& c = add_context(Api::OSMesa, context);
  c.system = &osmesa_system();
  c.system_state = std::move(state);
  c.format.double_buffered = false;
  c.format.depth = depth;
  c.format.stencil = stencil;
  c.format.alpha = format == OSMESA_RGBA || format == OSMESA_BGRA || format == OSMESA_ARGB ? 8 : 0;
  return context;
}

}  // namespace

OSMesaContext hook_OSMesaCreateContext(GLenum format, OSMesaContext share) {
  OSMesaContext context;
  {
    const RealCall real;
    context = REAL(OSMesaCreateContext)(format, share);
  }
  return record(context, format, 24, 8);  // what OSMesaCreateContext asks of Mesa
}

OSMesaContext hook_OSMesaCreateContextExt(GLenum format, GLint depth, GLint stencil, GLint accum,
                                          OSMesaContext share) {
  OSMesaContext context;
  {
    const RealCall real;
    context = REAL(OSMesaCreateContextExt)(format, depth, stencil, accum, share);
  }
  return record(context, format, depth, stencil);
}

OSMesaContext hook_OSMesaCreateContextAttribs(const int* attributes, OSMesaContext share) {
  auto create = REAL(OSMesaCreateContextAttribs);
  if (!create) return nullptr;
  OSMesaContext context;
  {
    const RealCall real;
    context = create(attributes, share);
  }
  int format = OSMESA_RGBA, depth = 24, stencil = 8;
  for (const int* a = attributes; a && a[0] != 0; a += 2) {
    if (a[0] == OSMESA_FORMAT) format = a[1];
    if (a[0] == OSMESA_DEPTH_BITS) depth = a[1];
    if (a[0] == OSMESA_STENCIL_BITS) stencil = a[1];
  }
  return record(context, static_cast<GLenum>(format), depth, stencil);
}

void hook_OSMesaDestroyContext(OSMesaContext context) {
  if (!RealCall::active()) {
    forget_context(context);
  }
  const RealCall real;
  REAL(OSMesaDestroyContext)(context);
}

GLboolean hook_OSMesaMakeCurrent(OSMesaContext context, void* buffer, GLenum type, GLsizei width,
                                 GLsizei height) {
  if (RealCall::active()) return REAL(OSMesaMakeCurrent)(context, buffer, type, width, height);
  // Re-MakeCurrent as a frame boundary: the frame so far goes into the buffer first.
  if (ContextRecord* c = current_context();
      c && c->api == Api::OSMesa && c->redirected && settings().osmesa.make_current) {
    try {
      present_frame(*c);
    } catch (...) {
    }
  }
  GLboolean ok;
  {
    const RealCall real;
    ok = REAL(OSMesaMakeCurrent)(context, buffer, type, width, height);
  }
  if (!ok) return ok;
  ContextRecord* c = find_context(context);
  make_current_record(c);
  if (!c || c->pass_through) return ok;
  try {
    OsmesaState& o = osmesa(*c);
    o.buffer = buffer;
    o.buffer_type = type;
    o.width = width;
    o.height = height;
    on_made_current(*c, buffer != nullptr, reinterpret_cast<std::uintptr_t>(buffer));
  } catch (...) {
    c->pass_through = true;
  }
  return ok;
}

OSMESAproc hook_OSMesaGetProcAddress(const char* name) {
  return hooked_proc_address(REAL(OSMesaGetProcAddress), name);
}

}  // namespace hdrshim
