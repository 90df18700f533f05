// Texture uploads, hooked only while HDRSHIM_TEXTURE_DUMP or HDRSHIM_TEXTURE_PACK asks for them
// (hook_for leaves the names unhooked otherwise: the program calls GL directly). Each 2-D or
// cube-face upload the unpack state lets us read is hashed; a dump queues it, a pack image of
// that hash goes up instead, as RGBA16F, and later mipmap levels of that texture are made from
// the same image.
#include "texture_hooks.hpp"

#include <cstdint>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

#include "context.hpp"
#include "gl_hook_support.hpp"
#include "hooks_internal.hpp"
#include "log.hpp"
#include "redirect.hpp"
#include "settings.hpp"
#include "texture_dump.hpp"
#include "texture_pack.hpp"
#include "texture_storage.hpp"
#include "texture_upload.hpp"

namespace hdrshim {

namespace {

struct TextureSettings {
  bool on = false;
  std::string dump_dir;
  bool pack = false;
  bool mutable_storage = false;  // glTexStorage2D made replaceable (texture_storage.hpp)
};

// Read once: these settings are not live (a reload cannot add hooks already resolved).
const TextureSettings& texture_settings() {
  static const TextureSettings s = [] {
    TextureSettings t;
    const Settings& all = settings();
    if (!all.enabled) return t;
    t.dump_dir = all.texture_dump_dir;
    t.pack = pack_has_entries();
    t.mutable_storage = t.pack && all.texture_storage_mutable;
    t.on = !t.dump_dir.empty() || t.pack;
    return t;
  }();
  return s;
}

// Textures whose level 0 came from the pack, by name and cube face (0 for 2-D): the image's
// hash. Names are the program's, across its contexts (games share one namespace).
struct Packed {
  std::mutex mutex;
  std::map<std::pair<GLuint, int>, std::uint64_t> textures;
};
Packed& packed() {
  static Packed p;
  return p;
}

// 2-D targets: the face index (0 for GL_TEXTURE_2D), -1 for others (arrays, 3-D, proxies).
int face_of(GLenum target) {
  if (target == GL_TEXTURE_2D) return 0;
  if (target >= GL_TEXTURE_CUBE_MAP_POSITIVE_X && target <= GL_TEXTURE_CUBE_MAP_NEGATIVE_Z)
    return static_cast<int>(target - GL_TEXTURE_CUBE_MAP_POSITIVE_X);
  return -1;
}

GLuint bound_texture(ContextRecord& c, GLenum target) {
  GLint name = 0;
  c.app_gl.GetIntegerv(
      target == GL_TEXTURE_2D ? GL_TEXTURE_BINDING_2D : GL_TEXTURE_BINDING_CUBE_MAP, &name);
  return static_cast<GLuint>(name);
}

// The unpack state of the program's context.
void read_unpack(ContextRecord& c, UnpackLayout& u) {
  c.app_gl.GetIntegerv(GL_UNPACK_ROW_LENGTH, &u.row_length);
  c.app_gl.GetIntegerv(GL_UNPACK_ALIGNMENT, &u.alignment);
  c.app_gl.GetIntegerv(GL_UNPACK_SKIP_PIXELS, &u.skip_pixels);
  c.app_gl.GetIntegerv(GL_UNPACK_SKIP_ROWS, &u.skip_rows);
  if (!c.gles) {
    GLint swap = 0;
    c.app_gl.GetIntegerv(GL_UNPACK_SWAP_BYTES, &swap);
    u.swap_bytes = swap != 0;
  }
}

GLuint unpack_buffer(ContextRecord& c) {
  GLint buffer = 0;
  if (c.app_gl.BindBuffer) c.app_gl.GetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &buffer);
  return static_cast<GLuint>(buffer);
}

// An upload from the program's pixel unpack buffer: `upload.pixels` is an offset into it. The
// bytes GL will read are copied out into `staged` and the upload pointed there; false when
// they cannot be (the range is outside the buffer, or it is mapped without
// GL_MAP_PERSISTENT_BIT: GL refuses the upload then too). The copy waits for the program's
// earlier writes into the buffer, as its upload itself does.
bool stage_from_buffer(ContextRecord& c, TextureUpload& upload,
                       std::vector<unsigned char>& staged) {
  const size_t offset = reinterpret_cast<std::uintptr_t>(upload.pixels);
  const size_t extent = unpack_extent(upload);
  if (extent == 0) return false;
  ErrorStash stash(c);
  GLint64 size = 0;
  c.app_gl.GetBufferParameteri64v(GL_PIXEL_UNPACK_BUFFER, GL_BUFFER_SIZE, &size);
  if (stash.failed() || size < 0 || offset > static_cast<size_t>(size) ||
      extent > static_cast<size_t>(size) - offset)
    return false;
  staged.resize(extent);
  if (!c.gles && c.app_gl.GetBufferSubData) {
    c.app_gl.GetBufferSubData(GL_PIXEL_UNPACK_BUFFER, static_cast<GLintptr>(offset),
                              static_cast<GLsizeiptr>(extent), staged.data());
  } else {  // ES has no glGetBufferSubData
    GLint mapped = 0;
    c.app_gl.GetBufferParameteriv(GL_PIXEL_UNPACK_BUFFER, GL_BUFFER_MAPPED, &mapped);
    if (mapped) return false;
    const void* p = c.app_gl.MapBufferRange(GL_PIXEL_UNPACK_BUFFER, static_cast<GLintptr>(offset),
                                            static_cast<GLsizeiptr>(extent), GL_MAP_READ_BIT);
    if (!p) return false;
    std::memcpy(staged.data(), p, extent);
    c.app_gl.UnmapBuffer(GL_PIXEL_UNPACK_BUFFER);
  }
  if (stash.failed()) return false;
  upload.pixels = staged.data();
  return true;
}

// Uploads `image` as level `level` of the bound texture at `target` with the unpack state at
// GL's defaults for the call, the program's put back after; false when GL refused it (the
// error is taken off, the program's own kept).
bool upload_float(ContextRecord& c, GLenum target, GLint level, const PackImage& image) {
  ErrorStash stash(c);
  const UnpackBufferOff no_buffer(c);
  GLint row_length = 0, skip_pixels = 0, skip_rows = 0, alignment = 4;
  c.app_gl.GetIntegerv(GL_UNPACK_ROW_LENGTH, &row_length);
  c.app_gl.GetIntegerv(GL_UNPACK_SKIP_PIXELS, &skip_pixels);
  c.app_gl.GetIntegerv(GL_UNPACK_SKIP_ROWS, &skip_rows);
  c.app_gl.GetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
  c.app_gl.PixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  c.app_gl.PixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
  c.app_gl.PixelStorei(GL_UNPACK_SKIP_ROWS, 0);
  c.app_gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  c.app_gl.TexImage2D(target, level, GL_RGBA16F, image.width, image.height, 0, GL_RGBA, GL_FLOAT,
                      image.rgba.data());
  c.app_gl.PixelStorei(GL_UNPACK_ROW_LENGTH, row_length);
  c.app_gl.PixelStorei(GL_UNPACK_SKIP_PIXELS, skip_pixels);
  c.app_gl.PixelStorei(GL_UNPACK_SKIP_ROWS, skip_rows);
  c.app_gl.PixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  return !stash.failed();
}

// Level 0 of the texture from the pack image of `hash`; false: the program's upload goes on.
bool replace_level0(ContextRecord& c, GLenum target, int face, std::uint64_t hash,
                    const TextureUpload& upload) {
  const std::shared_ptr<const PackImage> image = pack_image(hash);
  if (!image) return false;
  if (target != GL_TEXTURE_2D) {
    // A cube's faces must all be one square size: the pack's face is the program's size.
    if (image->width != upload.width || image->height != upload.height) {
      log_once(LogLevel::Warn, "texture-pack-cube " + hash_name(hash),
               "HDRSHIM_TEXTURE_PACK: " + hash_name(hash) + " is a cube-map face of " +
                   std::to_string(upload.width) + "x" + std::to_string(upload.height) +
                   ", and its pack image is " + std::to_string(image->width) + "x" +
                   std::to_string(image->height) + "; the program's face is used");
      return false;
    }
  }
  if (!upload_float(c, target, 0, *image)) {
    log_once(LogLevel::Warn, "texture-pack-gl " + hash_name(hash),
             "HDRSHIM_TEXTURE_PACK: GL refused " + hash_name(hash) + " as an RGBA16F texture of " +
                 std::to_string(image->width) + "x" + std::to_string(image->height) +
                 "; the program's texture is used");
    return false;
  }
  const GLuint name = bound_texture(c, target);
  const std::lock_guard lock(packed().mutex);
  packed().textures[{name, face}] = hash;
  return true;
}

// A mipmap level the program specifies for a packed texture: made from the pack image
// instead, and when it is the program's last (1x1), the pack's levels below it too.
bool replace_level(ContextRecord& c, GLenum target, GLint level, std::uint64_t hash,
                   const TextureUpload& upload) {
  const std::shared_ptr<const PackImage> image = pack_image(hash);
  if (!image) return false;
  PackImage at = pack_level(*image, level);
  if (!upload_float(c, target, level, at)) return false;
  const bool last = upload.width <= 1 && upload.height <= 1;
  for (GLint l = level + 1; last && (at.width > 1 || at.height > 1); ++l) {
    at = pack_level(at, 1);
    if (!upload_float(c, target, l, at)) return false;
  }
  return true;
}

// After level 0 was replaced from a sub-image: levels the program had allocated already
// (glTexImage2D with no pixels, then sub-images) would differ in size and format from the
// pack's level 0, so all of them are made from the pack image.
void replace_allocated_levels(ContextRecord& c, GLenum target, std::uint64_t hash) {
  GLint width = 0;
  c.app_gl.GetTexLevelParameteriv(target, 1, GL_TEXTURE_WIDTH, &width);
  if (width <= 0) return;
  TextureUpload last;  // the 1x1 level: the whole chain below 0
  last.width = last.height = 1;
  replace_level(c, target, 1, hash, last);
}

// A sub-image that is all of level 0 of a mutable texture (glTexImage2D without pixels, then
// glTexSubImage2D: many engines) can be replaced like a glTexImage2D; an immutable one
// (glTexStorage2D) cannot change its format.
bool replaceable_as_whole(ContextRecord& c, GLenum target, GLint x, GLint y,
                          const TextureUpload& upload, std::uint64_t hash) {
  if (x != 0 || y != 0 || c.gles) return false;  // ES 3.0 cannot ask a level's size
  GLint width = 0, height = 0, immutable = 0;
  {
    ErrorStash stash(c);
    c.app_gl.GetTexLevelParameteriv(target, 0, GL_TEXTURE_WIDTH, &width);
    c.app_gl.GetTexLevelParameteriv(target, 0, GL_TEXTURE_HEIGHT, &height);
    if (c.app_gl.VERSION_4_2)
      c.app_gl.GetTexParameteriv(target == GL_TEXTURE_2D ? GL_TEXTURE_2D : GL_TEXTURE_CUBE_MAP,
                                 GL_TEXTURE_IMMUTABLE_FORMAT, &immutable);
    if (stash.failed()) return false;
  }
  if (width != upload.width || height != upload.height) return false;
  if (immutable) {
    log_once(LogLevel::Warn, "texture-pack-immutable " + hash_name(hash),
             "HDRSHIM_TEXTURE_PACK: " + hash_name(hash) +
                 " goes into a texture of glTexStorage2D, whose format cannot change; the "
                 "program's texture is used");
    return false;
  }
  return true;
}

// The upload of an uncompressed call (format and type) and of a compressed one (its internal
// format and imageSize), as the hooks hand them on.
TextureUpload pixels_upload(GLsizei width, GLsizei height, GLenum format, GLenum type,
                            const void* pixels) {
  TextureUpload u;
  u.width = width, u.height = height, u.format = format, u.type = type;
  u.pixels = static_cast<const unsigned char*>(pixels);
  return u;
}

TextureUpload compressed_upload(GLsizei width, GLsizei height, GLenum format, GLsizei size,
                                const void* data) {
  TextureUpload u;
  u.width = width, u.height = height, u.format = format;
  u.compressed = true;
  u.compressed_size = size > 0 ? static_cast<size_t>(size) : 0;
  u.pixels = static_cast<const unsigned char*>(data);
  return u;
}

enum class Call { Image, SubImage };

// What becomes of one upload; true when it was done here (the program's call is not made).
// x, y: a sub-image's offset.
bool on_upload(ContextRecord* c, Call call, GLenum target, GLint level, TextureUpload& upload,
               GLint x = 0, GLint y = 0) {
  const TextureSettings& s = texture_settings();
  const int face = face_of(target);
  if (!c || !c->app_gl_loaded || face < 0 || level < 0) return false;
  std::optional<std::uint64_t> packed_hash;
  const bool pack = s.pack;
  if (pack) {
    const GLuint name = bound_texture(*c, target);
    const std::lock_guard lock(packed().mutex);
    const auto found = packed().textures.find({name, face});
    if (found != packed().textures.end()) packed_hash = found->second;
    // A new level 0 is a new picture: the texture is the pack's again only if it is in it.
    if (found != packed().textures.end() && call == Call::Image && level == 0)
      packed().textures.erase(found);
  }
  read_unpack(*c, upload.unpack);
  std::vector<unsigned char> staged;  // the bytes of an upload from a buffer object
  if (unpack_buffer(*c) != 0 && !stage_from_buffer(*c, upload, staged)) upload.pixels = nullptr;
  if (!upload.pixels || packed_size(upload) == 0) {
    // Nothing to read (storage only): a packed texture keeps the pack's picture.
    return packed_hash && level > 0 && call == Call::Image &&
           replace_level(*c, target, level, *packed_hash, upload);
  }
  const std::uint64_t hash = upload_hash(upload);
  if (!s.dump_dir.empty()) dump_texture(s.dump_dir, hash, upload);
  if (!pack) return false;
  if (call == Call::Image && level == 0) {
    return pack_has(hash) && replace_level0(*c, target, face, hash, upload);
  }
  if (!packed_hash) {
    if (level != 0 || !pack_has(hash) || !replaceable_as_whole(*c, target, x, y, upload, hash) ||
        !replace_level0(*c, target, face, hash, upload))
      return false;
    replace_allocated_levels(*c, target, hash);
    return true;
  }
  if (call == Call::Image) return replace_level(*c, target, level, *packed_hash, upload);
  // A part of a packed texture: the pack's picture stands for all of it.
  log_once(LogLevel::Info, "texture-pack-sub " + hash_name(*packed_hash),
           "HDRSHIM_TEXTURE_PACK: the program updates part of " + hash_name(*packed_hash) +
               ", which the pack replaced; the pack's picture is kept");
  return true;
}

// Runs on_upload without letting anything escape into the program; false on any failure.
template <typename... Args>
bool handled(Args&&... args) {
  try {
    return on_upload(std::forward<Args>(args)...);
  } catch (const std::exception& e) {
    log_once(LogLevel::Warn, "texture-upload-error",
             std::string("texture packs: ") + e.what() + "; the upload goes through unchanged");
  } catch (...) {
  }
  return false;
}

bool ours_to_watch() {
  return !RealCall::active();
}

}  // namespace

bool texture_hooks_on() {
  return texture_settings().on;
}

bool is_texture_hook(const char* name) {
  static const char* const names[] = {
#define HDRSHIM_TEXTURE_NAME(ret, name, params, args) #name,
#define HDRSHIM_TEXTURE_NAME_VOID(name, params, args) #name,
      HDRSHIM_TEXTURE_HOOKS(HDRSHIM_TEXTURE_NAME, HDRSHIM_TEXTURE_NAME_VOID)};
  for (const char* n : names) {
    if (std::strcmp(n, name) == 0) return true;
  }
  return false;
}

void hook_glTexImage2D(GLenum target, GLint level, GLint internal_format, GLsizei width,
                       GLsizei height, GLint border, GLenum format, GLenum type,
                       const void* pixels) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, TexImage2D, PFNGLTEXIMAGE2DPROC, glTexImage2D);
  if (!real) return;
  TextureUpload upload = pixels_upload(width, height, format, type, pixels);
  if (ours_to_watch() && border == 0 && handled(c, Call::Image, target, level, upload)) return;
  real(target, level, internal_format, width, height, border, format, type, pixels);
}

void hook_glTexSubImage2D(GLenum target, GLint level, GLint x, GLint y, GLsizei width,
                          GLsizei height, GLenum format, GLenum type, const void* pixels) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, TexSubImage2D, PFNGLTEXSUBIMAGE2DPROC, glTexSubImage2D);
  if (!real) return;
  TextureUpload upload = pixels_upload(width, height, format, type, pixels);
  if (ours_to_watch() && handled(c, Call::SubImage, target, level, upload, x, y)) return;
  real(target, level, x, y, width, height, format, type, pixels);
}

namespace {

void compressed_image(PFNGLCOMPRESSEDTEXIMAGE2DPROC real, ContextRecord* c, GLenum target,
                      GLint level, GLenum internal_format, GLsizei width, GLsizei height,
                      GLint border, GLsizei size, const void* data) {
  if (!real) return;
  TextureUpload upload = compressed_upload(width, height, internal_format, size, data);
  if (ours_to_watch() && border == 0 && handled(c, Call::Image, target, level, upload)) return;
  real(target, level, internal_format, width, height, border, size, data);
}

void compressed_sub_image(PFNGLCOMPRESSEDTEXSUBIMAGE2DPROC real, ContextRecord* c, GLenum target,
                          GLint level, GLint x, GLint y, GLsizei width, GLsizei height,
                          GLenum format, GLsizei size, const void* data) {
  if (!real) return;
  TextureUpload upload = compressed_upload(width, height, format, size, data);
  if (ours_to_watch() && handled(c, Call::SubImage, target, level, upload, x, y)) return;
  real(target, level, x, y, width, height, format, size, data);
}

}  // namespace

void hook_glCompressedTexImage2D(GLenum target, GLint level, GLenum internal_format, GLsizei width,
                                 GLsizei height, GLint border, GLsizei size, const void* data) {
  ContextRecord* c = current_context();
  compressed_image(
      GL_REAL(c, CompressedTexImage2D, PFNGLCOMPRESSEDTEXIMAGE2DPROC, glCompressedTexImage2D), c,
      target, level, internal_format, width, height, border, size, data);
}

void hook_glCompressedTexImage2DARB(GLenum target, GLint level, GLenum internal_format,
                                    GLsizei width, GLsizei height, GLint border, GLsizei size,
                                    const void* data) {
  ContextRecord* c = current_context();
  compressed_image(GL_EXT_REAL(PFNGLCOMPRESSEDTEXIMAGE2DPROC, glCompressedTexImage2DARB), c, target,
                   level, internal_format, width, height, border, size, data);
}

void hook_glCompressedTexSubImage2D(GLenum target, GLint level, GLint x, GLint y, GLsizei width,
                                    GLsizei height, GLenum format, GLsizei size, const void* data) {
  ContextRecord* c = current_context();
  compressed_sub_image(GL_REAL(c, CompressedTexSubImage2D, PFNGLCOMPRESSEDTEXSUBIMAGE2DPROC,
                               glCompressedTexSubImage2D),
                       c, target, level, x, y, width, height, format, size, data);
}

void hook_glCompressedTexSubImage2DARB(GLenum target, GLint level, GLint x, GLint y, GLsizei width,
                                       GLsizei height, GLenum format, GLsizei size,
                                       const void* data) {
  ContextRecord* c = current_context();
  compressed_sub_image(GL_EXT_REAL(PFNGLCOMPRESSEDTEXSUBIMAGE2DPROC, glCompressedTexSubImage2DARB),
                       c, target, level, x, y, width, height, format, size, data);
}

// glTexStorage2D while a pack may replace the texture: allocated mutable (texture_storage.hpp),
// else the program's own call.
void hook_glTexStorage2D(GLenum target, GLsizei levels, GLenum internal_format, GLsizei width,
                         GLsizei height) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, TexStorage2D, PFNGLTEXSTORAGE2DPROC, glTexStorage2D);
  if (!real) return;
  if (c && ours_to_watch() && texture_settings().mutable_storage &&
      allocate_mutable_storage(*c, target, levels, internal_format, width, height))
    return;
  real(target, levels, internal_format, width, height);
}

namespace {

// A direct-state-access call's 2-D texture, bound to GL_TEXTURE_2D of the active unit while
// this lives, so that the hooks' bind-based paths see it; the program's binding is put back.
// Not ok() for other targets (cube faces go through glTextureSubImage3D, not seen) or
// without GL 4.5.
class BoundForDsa {
 public:
  BoundForDsa(ContextRecord* c, GLuint texture) : c_(c) {
    if (!c_ || !c_->app_gl_loaded || !c_->app_gl.GetTextureParameteriv || texture == 0) return;
    ErrorStash stash(*c_);
    GLint target = 0;
    c_->app_gl.GetTextureParameteriv(texture, GL_TEXTURE_TARGET, &target);
    c_->app_gl.GetIntegerv(GL_TEXTURE_BINDING_2D, &previous_);
    if (stash.failed() || target != GL_TEXTURE_2D) return;
    c_->app_gl.BindTexture(GL_TEXTURE_2D, texture);
    ok_ = !stash.failed();
  }
  ~BoundForDsa() {
    if (!ok_) return;
    ErrorStash stash(*c_);
    c_->app_gl.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(previous_));
  }
  BoundForDsa(const BoundForDsa&) = delete;
  BoundForDsa& operator=(const BoundForDsa&) = delete;
  bool ok() const { return ok_; }

 private:
  ContextRecord* c_;
  GLint previous_ = 0;
  bool ok_ = false;
};

}  // namespace

void hook_glTextureStorage2D(GLuint texture, GLsizei levels, GLenum internal_format, GLsizei width,
                             GLsizei height) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, TextureStorage2D, PFNGLTEXTURESTORAGE2DPROC, glTextureStorage2D);
  if (!real) return;
  if (ours_to_watch() && texture_settings().mutable_storage) {
    const BoundForDsa bound(c, texture);
    if (bound.ok() &&
        allocate_mutable_storage(*c, GL_TEXTURE_2D, levels, internal_format, width, height))
      return;
  }
  real(texture, levels, internal_format, width, height);
}

void hook_glTextureSubImage2D(GLuint texture, GLint level, GLint x, GLint y, GLsizei width,
                              GLsizei height, GLenum format, GLenum type, const void* pixels) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, TextureSubImage2D, PFNGLTEXTURESUBIMAGE2DPROC, glTextureSubImage2D);
  if (!real) return;
  if (ours_to_watch()) {
    TextureUpload upload = pixels_upload(width, height, format, type, pixels);
    const BoundForDsa bound(c, texture);
    if (bound.ok() && handled(c, Call::SubImage, GL_TEXTURE_2D, level, upload, x, y)) return;
  }
  real(texture, level, x, y, width, height, format, type, pixels);
}

void hook_glCompressedTextureSubImage2D(GLuint texture, GLint level, GLint x, GLint y,
                                        GLsizei width, GLsizei height, GLenum format, GLsizei size,
                                        const void* data) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, CompressedTextureSubImage2D, PFNGLCOMPRESSEDTEXTURESUBIMAGE2DPROC,
                      glCompressedTextureSubImage2D);
  if (!real) return;
  if (ours_to_watch()) {
    TextureUpload upload = compressed_upload(width, height, format, size, data);
    const BoundForDsa bound(c, texture);
    if (bound.ok() && handled(c, Call::SubImage, GL_TEXTURE_2D, level, upload, x, y)) return;
  }
  real(texture, level, x, y, width, height, format, size, data);
}

// Deleted names are free for new textures, which are not the pack's until uploaded from it.
void hook_glDeleteTextures(GLsizei n, const GLuint* names) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, DeleteTextures, PFNGLDELETETEXTURESPROC, glDeleteTextures);
  if (!real) return;
  if (n > 0 && names && texture_settings().pack) {
    const std::lock_guard lock(packed().mutex);
    for (GLsizei i = 0; i < n; ++i) {
      for (int face = 0; face < 6; ++face) packed().textures.erase({names[i], face});
    }
  }
  real(n, names);
}

}  // namespace hdrshim
