// The implementation library's one export: the front library asks it for the hook of each
// name once, the first time that name is called.
#include <cstring>

#include "hooks_internal.hpp"
#include "log.hpp"
#include "real.hpp"
#include "settings.hpp"
#include "texture_hooks.hpp"

namespace hdrshim {

namespace {

struct Hook {
  const char* name;
  void* address;
};

#define HDRSHIM_ENTRY(ret, name, params, args) {#name, reinterpret_cast<void*>(&hook_##name)},
#define HDRSHIM_ENTRY_VOID(name, params, args) {#name, reinterpret_cast<void*>(&hook_##name)},
const Hook hooks[] = {HDRSHIM_HOOKS(HDRSHIM_ENTRY, HDRSHIM_ENTRY_VOID)};

}  // namespace

void* hook_for(const char* name) {
  if (!name) return nullptr;
  // Off, texture uploads go to GL directly: the front binds the real function at the first call.
  if (!texture_hooks_on() && is_texture_hook(name)) return nullptr;
  for (const Hook& h : hooks) {
    if (std::strcmp(h.name, name) == 0) return h.address;
  }
  return nullptr;
}

}  // namespace hdrshim

extern "C" __attribute__((visibility("default"))) void* hdrshim_impl_hook(
    const hdrshim_front* front, const char* name) {
  if (!front || front->version != HDRSHIM_FRONT_VERSION) return nullptr;
  hdrshim::set_front(front);
  if (!name) {
    const hdrshim::Settings& s = hdrshim::settings();  // warnings about the environment now
    hdrshim::log(hdrshim::LogLevel::Info,
                 s.enabled ? "loaded; tone mapping every redirected window" : "loaded; HDRSHIM=0");
    return reinterpret_cast<void*>(&hdrshim::hook_for);
  }
  return hdrshim::hook_for(name);
}
