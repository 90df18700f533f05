// The texture-upload hooks (texture_hooks.cpp): HDRSHIM_TEXTURE_DUMP and HDRSHIM_TEXTURE_PACK.
#pragma once

namespace hdrshim {

// Whether either variable asks for them (read once; not live). When false, hook_for leaves
// the texture names (HDRSHIM_TEXTURE_HOOKS in hooks.h) unhooked: no cost at all.
bool texture_hooks_on();
bool is_texture_hook(const char* name);

}  // namespace hdrshim
