// The implementation's hooks, one per name in hooks.h (hook_<name>), and the table that maps
// names to them.
#pragma once

#include <glad/gl.h>  // before hooks.h: it stands in for GL/gl.h

#include "hooks.h"
#include "real.hpp"

namespace hdrshim {

#define HDRSHIM_DECLARE(ret, name, params, args) ret hook_##name params;
#define HDRSHIM_DECLARE_VOID(name, params, args) void hook_##name params;
HDRSHIM_HOOKS(HDRSHIM_DECLARE, HDRSHIM_DECLARE_VOID)
#undef HDRSHIM_DECLARE
#undef HDRSHIM_DECLARE_VOID

// Our hook for `name`, or NULL when we do not hook it.
void* hook_for(const char* name);

// What the *GetProcAddress hooks return: our hook where the real implementation has the
// function (`real` non-NULL), else the real result.
template <typename F>
F wrap_proc_address(const char* name, F real) {
  if (!real) return real;
  void* hook = hook_for(name);
  return hook ? reinterpret_cast<F>(hook) : real;
}

// A GetProcAddress hook: the real `get` (may be NULL), asked as a real call, then wrapped.
template <typename Get, typename Name>
auto hooked_proc_address(Get get, Name name) -> decltype(get(name)) {
  if (!get) return nullptr;
  decltype(get(name)) real;
  {
    const RealCall call;
    real = get(name);
  }
  return wrap_proc_address(reinterpret_cast<const char*>(name), real);
}

}  // namespace hdrshim
