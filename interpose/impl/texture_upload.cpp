#include "texture_upload.hpp"

#include <squish.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

// The hash inlined into the shim: nothing of xxHash is exported or loaded at run time.
#define XXH_INLINE_ALL
#include <xxhash.h>

namespace hdrshim {

namespace {

// S3TC (EXT_texture_compression_s3tc, EXT_texture_sRGB): what llvmpipe and games use.
constexpr GLenum kDxt1Rgb = 0x83F0, kDxt1Rgba = 0x83F1, kDxt3 = 0x83F2, kDxt5 = 0x83F3;
constexpr GLenum kSrgbDxt1Rgb = 0x8C4C, kSrgbDxt1Rgba = 0x8C4D, kSrgbDxt3 = 0x8C4E,
                 kSrgbDxt5 = 0x8C4F;
constexpr GLenum kLuminance = 0x1909, kLuminanceAlpha = 0x190A;  // compatibility formats

int components(GLenum format) {
  switch (format) {
    case GL_RED:
    case GL_GREEN:
    case GL_BLUE:
    case GL_ALPHA:
    case kLuminance:
    case GL_RED_INTEGER:
    case GL_GREEN_INTEGER:
    case GL_BLUE_INTEGER:
      return 1;
    case GL_RG:
    case kLuminanceAlpha:
    case GL_RG_INTEGER:
      return 2;
    case GL_RGB:
    case GL_BGR:
    case GL_RGB_INTEGER:
    case GL_BGR_INTEGER:
      return 3;
    case GL_RGBA:
    case GL_BGRA:
    case GL_RGBA_INTEGER:
    case GL_BGRA_INTEGER:
      return 4;
    default:
      return 0;  // depth and stencil: not pictures
  }
}

// Bytes of a packed pixel type (all components in one value), 0 for per-component types.
size_t packed_type_size(GLenum type) {
  switch (type) {
    case GL_UNSIGNED_BYTE_3_3_2:
    case GL_UNSIGNED_BYTE_2_3_3_REV:
      return 1;
    case GL_UNSIGNED_SHORT_5_6_5:
    case GL_UNSIGNED_SHORT_5_6_5_REV:
    case GL_UNSIGNED_SHORT_4_4_4_4:
    case GL_UNSIGNED_SHORT_4_4_4_4_REV:
    case GL_UNSIGNED_SHORT_5_5_5_1:
    case GL_UNSIGNED_SHORT_1_5_5_5_REV:
      return 2;
    case GL_UNSIGNED_INT_8_8_8_8:
    case GL_UNSIGNED_INT_8_8_8_8_REV:
    case GL_UNSIGNED_INT_10_10_10_2:
    case GL_UNSIGNED_INT_2_10_10_10_REV:
    case GL_UNSIGNED_INT_10F_11F_11F_REV:
    case GL_UNSIGNED_INT_5_9_9_9_REV:
      return 4;
    default:
      return 0;
  }
}

size_t component_size(GLenum type) {
  switch (type) {
    case GL_UNSIGNED_BYTE:
    case GL_BYTE:
      return 1;
    case GL_UNSIGNED_SHORT:
    case GL_SHORT:
    case GL_HALF_FLOAT:
      return 2;
    case GL_UNSIGNED_INT:
    case GL_INT:
    case GL_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// squish's flags for an S3TC format; 0 for others.
int squish_flags(GLenum format) {
  switch (format) {
    case kDxt1Rgb:
    case kDxt1Rgba:
    case kSrgbDxt1Rgb:
    case kSrgbDxt1Rgba:
      return squish::kDxt1;
    case kDxt3:
    case kSrgbDxt3:
      return squish::kDxt3;
    case kDxt5:
    case kSrgbDxt5:
      return squish::kDxt5;
    default:
      return 0;
  }
}

size_t row_bytes(const TextureUpload& u) {
  return static_cast<size_t>(u.width) * bytes_per_pixel(u.format, u.type);
}

// Bytes from one row's start to the next's in the program's memory, under its unpack state.
size_t row_pitch(const TextureUpload& u) {
  const size_t pixel = bytes_per_pixel(u.format, u.type);
  const size_t length =
      static_cast<size_t>(u.unpack.row_length > 0 ? u.unpack.row_length : u.width);
  const size_t a = static_cast<size_t>(std::max(u.unpack.alignment, 1));
  return (length * pixel + a - 1) / a * a;
}

// Where row y starts, from the program's pointer.
size_t row_offset(const TextureUpload& u, GLsizei y) {
  return (static_cast<size_t>(u.unpack.skip_rows) + y) * row_pitch(u) +
         static_cast<size_t>(u.unpack.skip_pixels) * bytes_per_pixel(u.format, u.type);
}

const unsigned char* row_start(const TextureUpload& u, GLsizei y) {
  return u.pixels + row_offset(u, y);
}

template <typename Each>
void each_row(const TextureUpload& u, Each&& each) {
  if (u.compressed) {
    each(u.pixels, u.compressed_size);
    return;
  }
  const size_t bytes = row_bytes(u);
  const size_t length =
      static_cast<size_t>(u.unpack.row_length > 0 ? u.unpack.row_length : u.width);
  if (length == static_cast<size_t>(u.width) && bytes % std::max(u.unpack.alignment, 1) == 0) {
    each(row_start(u, 0), bytes * u.height);  // no padding: one block
    return;
  }
  for (GLsizei y = 0; y < u.height; ++y) each(row_start(u, y), bytes);
}

unsigned char expand(unsigned value, int bits) {
  const unsigned most = (1u << bits) - 1;
  return static_cast<unsigned char>((value * 255 + most / 2) / most);
}

}  // namespace

size_t bytes_per_pixel(GLenum format, GLenum type) {
  const int n = components(format);
  if (n == 0) return 0;
  if (const size_t packed = packed_type_size(type)) return packed;
  return static_cast<size_t>(n) * component_size(type);
}

size_t packed_size(const TextureUpload& u) {
  if (u.width <= 0 || u.height <= 0 || !u.pixels) return 0;
  if (u.compressed) return u.compressed_size;
  if (u.unpack.swap_bytes) return 0;  // rare: left alone
  return row_bytes(u) * static_cast<size_t>(u.height);
}

size_t unpack_extent(const TextureUpload& u) {
  if (u.width <= 0 || u.height <= 0) return 0;
  if (u.compressed) return u.compressed_size;
  if (u.unpack.swap_bytes || bytes_per_pixel(u.format, u.type) == 0) return 0;
  return row_offset(u, u.height - 1) + row_bytes(u);
}

std::uint64_t upload_hash(const TextureUpload& u) {
  XXH3_state_t state;
  XXH3_64bits_reset(&state);
  each_row(u, [&](const unsigned char* p, size_t n) { XXH3_64bits_update(&state, p, n); });
  const std::uint32_t words[4] = {static_cast<std::uint32_t>(u.width),
                                  static_cast<std::uint32_t>(u.height), u.format, u.type};
  unsigned char trailer[16];
  for (int i = 0; i < 4; ++i) {
    for (int b = 0; b < 4; ++b)
      trailer[i * 4 + b] = static_cast<unsigned char>(words[i] >> (8 * b));
  }
  XXH3_64bits_update(&state, trailer, sizeof trailer);
  return XXH3_64bits_digest(&state);
}

std::string hash_name(std::uint64_t hash) {
  char name[17];
  std::snprintf(name, sizeof name, "%016llx", static_cast<unsigned long long>(hash));
  return name;
}

std::vector<unsigned char> packed_bytes(const TextureUpload& u) {
  std::vector<unsigned char> out(packed_size(u));
  copy_packed_bytes(u, out.data());
  return out;
}

void copy_packed_bytes(const TextureUpload& u, unsigned char* out) {
  each_row(u, [&](const unsigned char* p, size_t n) {
    std::memcpy(out, p, n);
    out += n;
  });
}

bool decode_rgba8(const TextureUpload& u, const unsigned char* packed, size_t size,
                  std::vector<unsigned char>& rgba, std::string& why) {
  const size_t pixels = static_cast<size_t>(u.width) * u.height;
  rgba.assign(pixels * 4, 255);
  if (u.compressed) {
    const int flags = squish_flags(u.format);
    if (flags == 0) {
      why = "compressed format 0x" + hash_name(u.format).substr(12) + " is not decoded";
      return false;
    }
    const size_t blocks = static_cast<size_t>((u.width + 3) / 4) * ((u.height + 3) / 4);
    if (size < blocks * (flags == squish::kDxt1 ? 8 : 16)) {
      why = "fewer bytes than its size needs";
      return false;
    }
    squish::DecompressImage(rgba.data(), u.width, u.height, packed, flags);
    if (u.format == kDxt1Rgb || u.format == kSrgbDxt1Rgb) {
      for (size_t i = 0; i < pixels; ++i) rgba[i * 4 + 3] = 255;  // no alpha in the format
    }
    return true;
  }
  const unsigned char* p = packed;
  if (size < pixels * bytes_per_pixel(u.format, u.type)) {
    why = "fewer bytes than its size needs";
    return false;
  }
  auto each = [&](size_t size, auto&& pixel) {
    for (size_t i = 0; i < pixels; ++i) pixel(p + i * size, &rgba[i * 4]);
  };
  const bool bytes = u.type == GL_UNSIGNED_BYTE || (u.type == GL_UNSIGNED_INT_8_8_8_8_REV &&
                                                    (u.format == GL_RGBA || u.format == GL_BGRA));
  if (bytes) {
    switch (u.format) {
      case GL_RGBA:
        std::memcpy(rgba.data(), p, pixels * 4);
        return true;
      case GL_BGRA:
        each(4, [](const unsigned char* s, unsigned char* d) {
          d[0] = s[2], d[1] = s[1], d[2] = s[0], d[3] = s[3];
        });
        return true;
      case GL_RGB:
        each(3, [](const unsigned char* s, unsigned char* d) {
          d[0] = s[0], d[1] = s[1], d[2] = s[2];
        });
        return true;
      case GL_BGR:
        each(3, [](const unsigned char* s, unsigned char* d) {
          d[0] = s[2], d[1] = s[1], d[2] = s[0];
        });
        return true;
      case GL_RED:
        each(1, [](const unsigned char* s, unsigned char* d) { d[0] = s[0], d[1] = d[2] = 0; });
        return true;
      case GL_RG:
        each(2,
             [](const unsigned char* s, unsigned char* d) { d[0] = s[0], d[1] = s[1], d[2] = 0; });
        return true;
      case kLuminance:
        each(1, [](const unsigned char* s, unsigned char* d) { d[0] = d[1] = d[2] = s[0]; });
        return true;
      case kLuminanceAlpha:
        each(2, [](const unsigned char* s, unsigned char* d) {
          d[0] = d[1] = d[2] = s[0], d[3] = s[1];
        });
        return true;
      case GL_ALPHA:
        each(1,
             [](const unsigned char* s, unsigned char* d) { d[0] = d[1] = d[2] = 0, d[3] = s[0]; });
        return true;
      default:
        break;
    }
  }
  if (u.type == GL_UNSIGNED_SHORT_5_6_5 && u.format == GL_RGB) {
    each(2, [](const unsigned char* s, unsigned char* d) {
      const unsigned v = s[0] | (s[1] << 8);
      d[0] = expand(v >> 11, 5), d[1] = expand((v >> 5) & 63, 6), d[2] = expand(v & 31, 5);
    });
    return true;
  }
  if (u.type == GL_FLOAT && (u.format == GL_RGBA || u.format == GL_RGB)) {
    const int n = u.format == GL_RGBA ? 4 : 3;
    each(4 * n, [n](const unsigned char* s, unsigned char* d) {
      for (int k = 0; k < n; ++k) {
        float v;
        std::memcpy(&v, s + 4 * k, 4);
        d[k] = static_cast<unsigned char>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
      }
    });
    return true;
  }
  char text[64];
  std::snprintf(text, sizeof text, "format 0x%04x with type 0x%04x is not decoded", u.format,
                u.type);
  why = text;
  return false;
}

}  // namespace hdrshim
