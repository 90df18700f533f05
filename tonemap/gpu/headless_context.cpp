#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <string>

#include "gpu/hex_code.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

namespace {

std::string egl_error(const char* what) {
  return std::string("EGL: ") + what + " failed (error " +
         hex_code(static_cast<unsigned>(eglGetError())) + ")";
}

ProcAddress egl_proc(const char* name) {
  return reinterpret_cast<ProcAddress>(eglGetProcAddress(name));
}

// OSMesa is opened when a context first asks for it, not linked: it brings LLVM with it, whose
// loading and relocation took 75 ms of every hdrtm start on the 2-core VM of docs/hdrtm.md,
// for the one option (--gl osmesa) that uses it.
struct OsMesa {
  decltype(&OSMesaCreateContextAttribs) create_context_attribs = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc_address = nullptr;
  std::string error;  // why not, when a function is missing
};

const OsMesa& osmesa() {
  static const OsMesa api = [] {
    void* library = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
    if (!library) library = dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL);
    OsMesa found;
    if (!library) {  // never closed: contexts and their functions outlive calls
      found.error = dlerror();
      return found;
    }
    found.create_context_attribs = reinterpret_cast<decltype(&OSMesaCreateContextAttribs)>(
        dlsym(library, "OSMesaCreateContextAttribs"));
    found.make_current =
        reinterpret_cast<decltype(&OSMesaMakeCurrent)>(dlsym(library, "OSMesaMakeCurrent"));
    found.destroy_context =
        reinterpret_cast<decltype(&OSMesaDestroyContext)>(dlsym(library, "OSMesaDestroyContext"));
    found.get_proc_address =
        reinterpret_cast<decltype(&OSMesaGetProcAddress)>(dlsym(library, "OSMesaGetProcAddress"));
    if (!found.create_context_attribs || !found.make_current || !found.destroy_context ||
        !found.get_proc_address) {
      found.error = "a function is missing from libOSMesa";
    }
    return found;
  }();
  return api;
}

ProcAddress osmesa_proc(const char* name) {
  return reinterpret_cast<ProcAddress>(osmesa().get_proc_address(name));
}

}  // namespace

std::unique_ptr<HeadlessContext> HeadlessContext::create_osmesa() {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  const OsMesa& api = osmesa();
  if (!api.error.empty()) throw GpuError("OSMesa: cannot load it: " + api.error);
  OSMesaContext context = api.create_context_attribs(attribs, nullptr);
  if (!context) throw GpuError("OSMesa: cannot create an OpenGL 3.3 core context");
  std::unique_ptr<HeadlessContext> self(new HeadlessContext);
  self->backend_ = HeadlessBackend::OSMesa;
  self->context_ = context;
  self->make_current();
  return self;
}

std::unique_ptr<HeadlessContext> HeadlessContext::create(GlApi api, HeadlessBackend backend) {
  if (backend == HeadlessBackend::OSMesa) {
    if (api == GlApi::OpenGLES) throw GpuError("OSMesa has no OpenGL ES contexts; use EGL");
    return create_osmesa();
  }
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) throw GpuError("EGL: eglGetPlatformDisplayEXT is not available");
  EGLDisplay display =
      get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) throw GpuError(egl_error("surfaceless display"));
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) throw GpuError(egl_error("eglInitialize"));

  std::unique_ptr<HeadlessContext> self(new HeadlessContext);
  self->display_ = display;
  self->api_ = api;
  const bool gles = api == GlApi::OpenGLES;
  if (!eglBindAPI(gles ? EGL_OPENGL_ES_API : EGL_OPENGL_API))
    throw GpuError(egl_error("eglBindAPI"));
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                   gles ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &count) || count == 0) {
    throw GpuError(egl_error("eglChooseConfig"));
  }
  const EGLint gl_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                               3,
                               EGL_CONTEXT_MINOR_VERSION,
                               3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  const EGLint gles_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0,
                                 EGL_NONE};
  EGLContext context =
      eglCreateContext(display, config, EGL_NO_CONTEXT, gles ? gles_attribs : gl_attribs);
  if (context == EGL_NO_CONTEXT) throw GpuError(egl_error("eglCreateContext"));
  self->context_ = context;
  self->make_current();
  return self;
}

HeadlessContext::~HeadlessContext() {
  if (backend_ == HeadlessBackend::OSMesa) {
    if (context_) osmesa().destroy_context(static_cast<OSMesaContext>(context_));
    return;
  }
  if (!display_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_) eglDestroyContext(display_, context_);
  // The display is shared process-wide by EGL; terminating it would pull it from under any
  // other user, so it is left initialised.
}

void HeadlessContext::make_current() {
  if (backend_ == HeadlessBackend::OSMesa) {
    if (!osmesa().make_current(static_cast<OSMesaContext>(context_), osmesa_buffer_,
                               GL_UNSIGNED_BYTE, 1, 1)) {
      throw GpuError("OSMesa: OSMesaMakeCurrent failed");
    }
    return;
  }
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    throw GpuError(egl_error("eglMakeCurrent"));
  }
}

ProcLoader HeadlessContext::loader() const {
  return backend_ == HeadlessBackend::OSMesa ? osmesa_proc : egl_proc;
}

}  // namespace tonemap::gpu
