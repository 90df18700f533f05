// glTexStorage2D under a texture pack (texture_hooks.cpp): an immutable texture's format can
// never become the pack's RGBA16F, so while a pack is in use the 2-D and cube textures a
// program allocates this way are allocated level by level instead (HDRSHIM_TEXTURE_STORAGE,
// docs/shim.md "Texture packs"). Everything the program then does with them works as before,
// except what needs immutability itself: glTextureView refuses them, and
// GL_TEXTURE_IMMUTABLE_FORMAT reads 0.
#pragma once

#include <glad/gl.h>

#include "context.hpp"

namespace hdrshim {

// Allocates `levels` levels of `internal_format` at `width` x `height` (halved down each
// level) for the texture bound to `target` (GL_TEXTURE_2D or GL_TEXTURE_CUBE_MAP) as mutable
// levels, with GL_TEXTURE_MAX_LEVEL levels - 1 so that it is complete exactly when the
// immutable one would be. False (nothing changed) where the call is one GL would refuse, the
// format is not a picture's (depth, stencil, integer: never replaced) or GL refused a level:
// the caller then makes the program's own call.
bool allocate_mutable_storage(ContextRecord& c, GLenum target, GLsizei levels,
                              GLenum internal_format, GLsizei width, GLsizei height);

}  // namespace hdrshim
