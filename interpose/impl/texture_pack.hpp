// HDRSHIM_TEXTURE_PACK: the folder of <hash>.exr / <hash>.hdr images that stand in for the
// program's textures, indexed once at start, each image read when a texture needs it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hdrshim {

// A pack image as the upload takes it: RGBA float, rows in upload order (the file's top row
// first, as the dumps write them).
struct PackImage {
  int width = 0, height = 0;
  std::vector<float> rgba;
};

// Whether the pack folder names any image (false when the variable is unset: then no hook
// hashes anything for the pack).
bool pack_has_entries();
// Whether `hash` has an image in the pack that has not failed to read.
bool pack_has(std::uint64_t hash);
// The image for `hash`, read on first use (the last few read are kept); NULL when there is none or
// it is malformed (reported once, with its path and why; the program's texture is used instead).
// Never throws.
std::shared_ptr<const PackImage> pack_image(std::uint64_t hash);

// Mipmap level `level` of `image` by repeated 2x2 box filtering (sizes halve, rounded down, to
// 1), as glGenerateMipmap makes them; level 0 is the image itself.
PackImage pack_level(const PackImage& image, int level);

}  // namespace hdrshim
