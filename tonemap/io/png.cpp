// 8-bit PNG: read through stb_image; written as the format defines it (PNG 1.2: signature,
// IHDR, IDAT, IEND, each chunk with its CRC) around libdeflate's zlib stream. stb_image_write
// spent 87-156 ms on a 1024x512 RGB image here, most of it in its own deflate; every row
// filtered with Sub and libdeflate at level 1 take 8-14 ms for files of about the size of
// Paeth's at level 6 (filter and level chosen by measurement, see write_png).
#include <libdeflate.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/stb_codec.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

Image read_png(const std::string& path) {
  const std::vector<unsigned char> bytes = io::read_bytes(path);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || !std::equal(kSignature, kSignature + 8, bytes.begin())) {
    throw IoError(path, "not a PNG file");
  }
  const io::StbDecoded decoded = io::stb_decode(path, bytes, "PNG");
  const bool grey = decoded.channels <= 2;
  const bool alpha = decoded.channels == 2 || decoded.channels == 4;
  // Straight to float through a table: one lookup a sample, no double-precision copy.
  float srgb_to_linear[256];
  for (int v = 0; v < 256; ++v) srgb_to_linear[v] = static_cast<float>(srgb_decode(v / 255.0));
  Image image(decoded.width, decoded.height, alpha ? 4 : 3);
  for (size_t i = 0; i < image.pixels(); ++i) {
    const unsigned char* src = &decoded.bytes[i * decoded.channels];
    float* dst = image.pixel(i);
    for (int c = 0; c < 3; ++c) dst[c] = srgb_to_linear[grey ? src[0] : src[c]];
    if (alpha) dst[3] = src[decoded.channels - 1] / 255.0f;
  }
  return image;
}

namespace {

void append_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<unsigned char>(v >> shift));
}

// Length, type, data, and the CRC-32 of type and data.
void append_chunk(std::vector<unsigned char>& out, const char (&type)[5], const unsigned char* data,
                  size_t size) {
  append_u32(out, static_cast<std::uint32_t>(size));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  append_u32(out, libdeflate_crc32(0, out.data() + start, size + 4));
}

}  // namespace

void write_png(const std::string& path, const Image8& image) {
  check_dimensions(path, image.width, image.height);
  static const unsigned char kColourType[] = {0, 0, 4, 2, 6};  // by channels: Y, YA, RGB, RGBA
  if (image.channels < 1 || image.channels > 4) {
    throw IoError(path, "PNG output needs 1 to 4 channels");
  }
  // Every row Sub-filtered (each byte minus the same channel of the pixel before): on the
  // real images it compresses as well as per-row adaptive choices, at a fraction of the time.
  const size_t stride = static_cast<size_t>(image.width) * image.channels;
  std::vector<unsigned char> filtered((stride + 1) * image.height);
  for (int y = 0; y < image.height; ++y) {
    const unsigned char* row = image.data.data() + y * stride;
    unsigned char* out = filtered.data() + y * (stride + 1);
    out[0] = 1;  // Sub
    for (size_t x = 0; x < stride; ++x) {
      out[1 + x] = static_cast<unsigned char>(
          row[x] - (x >= static_cast<size_t>(image.channels) ? row[x - image.channels] : 0));
    }
  }
  libdeflate_compressor* compressor = libdeflate_alloc_compressor(1);
  if (!compressor) throw IoError(path, "cannot encode PNG data (out of memory)");
  std::vector<unsigned char> zlib(libdeflate_zlib_compress_bound(compressor, filtered.size()));
  const size_t compressed = libdeflate_zlib_compress(compressor, filtered.data(), filtered.size(),
                                                     zlib.data(), zlib.size());
  libdeflate_free_compressor(compressor);
  if (compressed == 0) throw IoError(path, "cannot encode PNG data");

  std::vector<unsigned char> bytes = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  bytes.reserve(compressed + 64);
  unsigned char header[13];
  for (int i = 0; i < 4; ++i) {
    header[i] = static_cast<unsigned char>(static_cast<std::uint32_t>(image.width) >> (24 - 8 * i));
    header[4 + i] =
        static_cast<unsigned char>(static_cast<std::uint32_t>(image.height) >> (24 - 8 * i));
  }
  header[8] = 8;  // bits a sample
  header[9] = kColourType[image.channels];
  header[10] = header[11] = header[12] = 0;  // deflate, adaptive filtering, no interlace
  append_chunk(bytes, "IHDR", header, sizeof header);
  // A chunk holds at most 2^31 - 1 bytes; the stream is split into IDAT chunks of 1 GiB.
  constexpr size_t kMaxChunk = size_t{1} << 30;
  for (size_t at = 0; at < compressed; at += kMaxChunk)
    append_chunk(bytes, "IDAT", zlib.data() + at, std::min(kMaxChunk, compressed - at));
  append_chunk(bytes, "IEND", nullptr, 0);
  io::write_bytes_atomically(path, bytes);
}

}  // namespace tonemap
