#include "texture_storage.hpp"

#include <algorithm>
#include <cstddef>

#include "gl_hook_support.hpp"
#include "log.hpp"
#include "redirect.hpp"

namespace hdrshim {

namespace {

// A level of `internal_format` allocated without pixels: glTexImage2D's format and type for
// it, or for a compressed format the bytes of one 4x4 block (glCompressedTexImage2D).
struct LevelFormat {
  GLenum format = 0, type = 0;
  size_t block_bytes = 0;
};

// The sized colour formats glTexStorage2D takes for pictures, with the one format/type pair
// ES 3.0's table allows for each (desktop GL takes it too).
bool level_format(GLenum f, LevelFormat& out) {
  switch (f) {
    case GL_RGBA8:
    case GL_SRGB8_ALPHA8:
    case GL_RGBA4:
    case GL_RGB5_A1:
    case GL_RGBA2:
      out = {GL_RGBA, GL_UNSIGNED_BYTE};
      return true;
    case GL_RGB8:
    case GL_SRGB8:
    case GL_RGB565:
    case GL_RGB4:
    case GL_RGB5:
    case GL_R3_G3_B2:
      out = {GL_RGB, GL_UNSIGNED_BYTE};
      return true;
    case GL_RG8:
      out = {GL_RG, GL_UNSIGNED_BYTE};
      return true;
    case GL_R8:
      out = {GL_RED, GL_UNSIGNED_BYTE};
      return true;
    case GL_RGBA16:
    case GL_RGBA12:
      out = {GL_RGBA, GL_UNSIGNED_SHORT};
      return true;
    case GL_RGB16:
    case GL_RGB12:
    case GL_RGB10:
      out = {GL_RGB, GL_UNSIGNED_SHORT};
      return true;
    case GL_RG16:
      out = {GL_RG, GL_UNSIGNED_SHORT};
      return true;
    case GL_R16:
      out = {GL_RED, GL_UNSIGNED_SHORT};
      return true;
    case GL_RGBA16F:
    case GL_RGBA32F:
      out = {GL_RGBA, GL_FLOAT};
      return true;
    case GL_RGB16F:
    case GL_RGB32F:
      out = {GL_RGB, GL_FLOAT};
      return true;
    case GL_RG16F:
    case GL_RG32F:
      out = {GL_RG, GL_FLOAT};
      return true;
    case GL_R16F:
    case GL_R32F:
      out = {GL_RED, GL_FLOAT};
      return true;
    case GL_RGB10_A2:
      out = {GL_RGBA, GL_UNSIGNED_INT_2_10_10_10_REV};
      return true;
    case GL_R11F_G11F_B10F:
      out = {GL_RGB, GL_UNSIGNED_INT_10F_11F_11F_REV};
      return true;
    case GL_RGB9_E5:
      out = {GL_RGB, GL_UNSIGNED_INT_5_9_9_9_REV};
      return true;
    // S3TC and its sRGB forms, RGTC 1, ETC2 RGB, EAC R11: 8 bytes a block.
    case 0x83F0:
    case 0x83F1:
    case 0x8C4C:
    case 0x8C4D:
    case GL_COMPRESSED_RED_RGTC1:
    case GL_COMPRESSED_SIGNED_RED_RGTC1:
    case GL_COMPRESSED_RGB8_ETC2:
    case GL_COMPRESSED_SRGB8_ETC2:
    case GL_COMPRESSED_RGB8_PUNCHTHROUGH_ALPHA1_ETC2:
    case GL_COMPRESSED_SRGB8_PUNCHTHROUGH_ALPHA1_ETC2:
    case GL_COMPRESSED_R11_EAC:
    case GL_COMPRESSED_SIGNED_R11_EAC:
      out = {0, 0, 8};
      return true;
    // DXT3, DXT5 and their sRGB forms, RGTC 2, BPTC, ETC2 with EAC alpha, EAC RG11: 16.
    case 0x83F2:
    case 0x83F3:
    case 0x8C4E:
    case 0x8C4F:
    case GL_COMPRESSED_RG_RGTC2:
    case GL_COMPRESSED_SIGNED_RG_RGTC2:
    case GL_COMPRESSED_RGBA_BPTC_UNORM:
    case GL_COMPRESSED_SRGB_ALPHA_BPTC_UNORM:
    case GL_COMPRESSED_RGB_BPTC_SIGNED_FLOAT:
    case GL_COMPRESSED_RGB_BPTC_UNSIGNED_FLOAT:
    case GL_COMPRESSED_RGBA8_ETC2_EAC:
    case GL_COMPRESSED_SRGB8_ALPHA8_ETC2_EAC:
    case GL_COMPRESSED_RG11_EAC:
    case GL_COMPRESSED_SIGNED_RG11_EAC:
      out = {0, 0, 16};
      return true;
    default:
      return false;
  }
}

// glTexStorage2D's own checks: what it would refuse is left to it, so the program gets GL's
// error for it.
bool storage_call_valid(ContextRecord& c, GLenum target, GLsizei levels, GLsizei width,
                        GLsizei height) {
  if (levels < 1 || width < 1 || height < 1) return false;
  if (target == GL_TEXTURE_CUBE_MAP && width != height) return false;
  int most = 1;
  for (GLsizei size = std::max(width, height); size > 1; size /= 2) ++most;
  if (levels > most) return false;
  GLint immutable = 0;
  c.app_gl.GetTexParameteriv(target, GL_TEXTURE_IMMUTABLE_FORMAT, &immutable);
  return immutable == 0;  // a second glTexStorage2D is the program's error to get
}

}  // namespace

bool allocate_mutable_storage(ContextRecord& c, GLenum target, GLsizei levels,
                              GLenum internal_format, GLsizei width, GLsizei height) {
  if (!c.app_gl_loaded || c.gles) return false;  // ES: a pack cannot replace sub-images anyway
  if (target != GL_TEXTURE_2D && target != GL_TEXTURE_CUBE_MAP) return false;
  LevelFormat f;
  if (!level_format(internal_format, f)) return false;
  ErrorStash stash(c);
  if (!storage_call_valid(c, target, levels, width, height) || stash.failed()) return false;
  const UnpackBufferOff no_buffer(c);
  const int faces = target == GL_TEXTURE_CUBE_MAP ? 6 : 1;
  for (GLint level = 0; level < levels; ++level) {
    const GLsizei w = std::max(width >> level, 1), h = std::max(height >> level, 1);
    for (int face = 0; face < faces; ++face) {
      const GLenum at =
          faces == 1 ? target : static_cast<GLenum>(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face);
      if (f.block_bytes) {
        const size_t bytes = static_cast<size_t>((w + 3) / 4) * ((h + 3) / 4) * f.block_bytes;
        c.app_gl.CompressedTexImage2D(at, level, internal_format, w, h, 0,
                                      static_cast<GLsizei>(bytes), nullptr);
      } else {
        c.app_gl.TexImage2D(at, level, static_cast<GLint>(internal_format), w, h, 0, f.format,
                            f.type, nullptr);
      }
    }
    if (stash.failed()) {
      // Levels made so far stay mutable and are redefined by the program's own call.
      return false;
    }
  }
  GLint max_level = 1000;  // the program may have lowered it before
  c.app_gl.GetTexParameteriv(target, GL_TEXTURE_MAX_LEVEL, &max_level);
  c.app_gl.TexParameteri(target, GL_TEXTURE_MAX_LEVEL, std::min(max_level, levels - 1));
  if (stash.failed()) return false;
  log_once(LogLevel::Info, "texture-storage-mutable",
           "texture packs: textures of glTexStorage2D are allocated mutable, so that pack images "
           "can replace them (HDRSHIM_TEXTURE_STORAGE=keep: as the program asks)");
  return true;
}

}  // namespace hdrshim
