// The implementation's hooks, one per name in hooks.h (hook_<name>), and the table that maps
// names to them.
#pragma once

#include <glad/gl.h>  // before hooks.h: it stands in for GL/gl.h

#include "hooks.h"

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

}  // namespace hdrshim
