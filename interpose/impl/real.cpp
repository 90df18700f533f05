#include "real.hpp"

#include <dlfcn.h>

#include <cstring>

namespace hdrshim {

namespace {

const hdrshim_front* front_library = nullptr;
thread_local int real_depth = 0;

void* from_loaded_libraries(const char* name) {
  static const char* const libraries[] = {"libGL.so.1",     "libGLX.so.0",    "libEGL.so.1",
                                          "libOSMesa.so.8", "libGLESv2.so.2", "libX11.so.6",
                                          "libXrandr.so.2", "libXxf86vm.so.1"};
  for (const char* library : libraries) {
    void* handle = dlopen(library, RTLD_LAZY | RTLD_NOLOAD);  // only what the program loaded
    if (!handle) continue;
    void* p = dlsym(handle, name);
    dlclose(handle);
    if (p) return p;
  }
  return nullptr;
}

void* from_get_proc_address(const char* name) {
  if (std::strncmp(name, "glX", 3) == 0) {
    auto get = REAL(glXGetProcAddressARB);
    return get ? reinterpret_cast<void*>(get(reinterpret_cast<const GLubyte*>(name))) : nullptr;
  }
  if (std::strncmp(name, "egl", 3) == 0) {
    auto get = REAL(eglGetProcAddress);
    return get ? reinterpret_cast<void*>(get(name)) : nullptr;
  }
  return nullptr;
}

}  // namespace

void set_front(const hdrshim_front* front) {
  front_library = front;
}

bool is_front(const void* address) {
  return front_library && front_library->is_front(address);
}

void* find_real(const char* name) {
  void* p = front_library ? front_library->real(name) : nullptr;
  if (!p) p = from_loaded_libraries(name);
  if (!p && std::strcmp(name, "glXGetProcAddressARB") != 0 &&
      std::strcmp(name, "eglGetProcAddress") != 0)
    p = from_get_proc_address(name);
  return p && !is_front(p) ? p : nullptr;
}

RealCall::RealCall() {
  ++real_depth;
}
RealCall::~RealCall() {
  --real_depth;
}
bool RealCall::active() {
  return real_depth > 0;
}

}  // namespace hdrshim
