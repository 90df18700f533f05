// One texture upload as the program made it (glTexImage2D, glCompressedTexImage2D and their
// SubImage forms): the bytes GL reads under the unpack state, gathered without the rows'
// padding, the hash that names it in dumps and packs, and its pixels as 8-bit RGBA for a PNG.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glad/gl.h>

namespace hdrshim {

// Where GL reads an uncompressed upload's rows from (GL_UNPACK_*), as the program set it.
struct UnpackLayout {
  GLint row_length = 0, alignment = 4, skip_pixels = 0, skip_rows = 0;
  bool swap_bytes = false;
};

struct TextureUpload {
  GLsizei width = 0, height = 0;
  // Uncompressed: format and type; compressed: the internal format, and type 0.
  GLenum format = 0, type = 0;
  bool compressed = false;
  const unsigned char* pixels = nullptr;  // the program's pointer
  size_t compressed_size = 0;             // compressed: imageSize
  UnpackLayout unpack;
};

// Bytes of one pixel of format/type, 0 when GL would refuse the pair or it is not a colour
// (depth, stencil).
size_t bytes_per_pixel(GLenum format, GLenum type);
// The tightly packed size of the upload (rows without padding), 0 when it cannot be read.
size_t packed_size(const TextureUpload& upload);

// Bytes from the program's pointer (or offset into its unpack buffer) to the end of the last
// one GL reads: what must be readable there. 0 when the upload cannot be read.
size_t unpack_extent(const TextureUpload& upload);

// XXH3-64 of the packed bytes, rows in the order GL reads them, then width, height, format and
// type as four little-endian 32-bit words (docs/shim.md, "Texture packs"). Needs packed_size > 0.
std::uint64_t upload_hash(const TextureUpload& upload);
// "0123456789abcdef": the hash as the file names write it.
std::string hash_name(std::uint64_t hash);

// The packed bytes themselves (what a dump keeps until it is written), or copied to `out`
// (packed_size bytes).
std::vector<unsigned char> packed_bytes(const TextureUpload& upload);
void copy_packed_bytes(const TextureUpload& upload, unsigned char* out);

// The packed bytes of an upload described by `upload` (its pointer unused) as 8-bit RGBA, rows
// in upload order; false with `why` when the format is not one the dumps decode.
bool decode_rgba8(const TextureUpload& upload, const unsigned char* packed, size_t size,
                  std::vector<unsigned char>& rgba, std::string& why);

}  // namespace hdrshim
