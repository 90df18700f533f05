// Radiance pictures (.hdr), read by hand. stb_image, the reader before, and the Debian
// libraries that read them (OpenCV, OpenImageIO, pfstools) take every picture as "-Y N +X M"
// RGBE and know no old-style run lengths; the format has eight orientations, XYZE pixels and
// two run-length encodings (Ward, "The RADIANCE Picture File Format", and Radiance's
// src/common/color.c and resolu.c). Decoded values are stb_image's and OpenCV's, m 2^(e-136)
// exactly; Radiance itself adds half a step, (m + 0.5) 2^(e-136).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/byte_reader.hpp"
#include "io/growing_image.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

namespace {

constexpr size_t kMaxHeaderLine = size_t{1} << 20;
constexpr int kMinRunLengthScanline = 8;       // shorter and longer scanlines are never
constexpr int kMaxRunLengthScanline = 0x7fff;  // run-length encoded (color.c's MINELEN, MAXELEN)

// CIE XYZ to linear sRGB / Rec. 709 (D65 white), the inverse of the matrix of the Rec. 709
// chromaticities; the test derives it from them.
constexpr double kXyzToRgb[3][3] = {
    {3.2409699419, -1.5373831776, -0.4986107603},
    {-0.9692436363, 1.8759675015, 0.0415550574},
    {0.0556300797, -0.2039769589, 1.0569715142},
};

std::string quoted(const std::string& text) {
  return "'" + (text.size() > 80 ? text.substr(0, 80) + "..." : text) + "'";
}

// The line from here to its '\n' (not included), or its first `limit` bytes when it is
// longer; nullopt at the end of the file.
std::optional<std::string> read_line(io::ByteReader& in, size_t limit) {
  std::string line;
  for (;;) {
    const int c = in.get();
    if (c < 0) {
      if (line.empty()) return std::nullopt;
      return line;
    }
    if (c == '\n' || line.size() == limit) return line;
    line += static_cast<char>(c);
  }
}

// The resolution line: two axes, major (the order of the scanlines) first.
struct Resolution {
  bool y_major = true;        // scanlines are rows (else columns)
  bool x_decreasing = false;  // right to left
  bool y_decreasing = true;   // top to bottom (y grows upwards, as in Radiance)
  long long width = 0, height = 0;
};

std::optional<Resolution> parse_resolution(const std::string& line) {
  // "{+-}{XY} n {+-}{YX} m", single spaces as Radiance writes them; a trailing space or CR
  // (a file that went through a text editor) is let pass.
  size_t pos = 0;
  auto axis = [&](char& name, bool& decreasing) {
    if (pos + 2 > line.size() || (line[pos] != '-' && line[pos] != '+') ||
        (line[pos + 1] != 'X' && line[pos + 1] != 'Y'))
      return false;
    decreasing = line[pos] == '-';
    name = line[pos + 1];
    pos += 2;
    return true;
  };
  auto number = [&](long long& value) {
    if (pos >= line.size() || line[pos] != ' ') return false;
    ++pos;
    const size_t start = pos;
    value = 0;
    while (pos < line.size() && line[pos] >= '0' && line[pos] <= '9') {
      value = std::min(value * 10 + (line[pos] - '0'), 1LL << 40);  // huge stays huge
      ++pos;
    }
    return pos > start;
  };
  char first = 0, second = 0;
  bool first_decreasing = false, second_decreasing = false;
  long long first_size = 0, second_size = 0;
  if (!axis(first, first_decreasing) || !number(first_size) || pos >= line.size() ||
      line[pos++] != ' ' || !axis(second, second_decreasing) || !number(second_size) ||
      first == second)
    return std::nullopt;
  while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\r')) ++pos;
  if (pos != line.size()) return std::nullopt;
  Resolution r;
  r.y_major = first == 'Y';
  (r.y_major ? r.y_decreasing : r.x_decreasing) = first_decreasing;
  (r.y_major ? r.x_decreasing : r.y_decreasing) = second_decreasing;
  r.height = r.y_major ? first_size : second_size;
  r.width = r.y_major ? second_size : first_size;
  return r;
}

struct Header {
  bool xyz = false;
  Resolution resolution;
};

Header read_header(io::ByteReader& in) {
  const std::string& path = in.path();
  const std::optional<std::string> signature = read_line(in, kMaxHeaderLine);
  if (!signature || signature->compare(0, 2, "#?") != 0)
    throw IoError(path, "not a Radiance .hdr file (no #? signature such as #?RADIANCE)");
  Header header;
  for (;;) {
    const std::optional<std::string> line = read_line(in, kMaxHeaderLine);
    if (!line) throw IoError(path, "truncated Radiance .hdr header (no empty line ends it)");
    if (line->size() == kMaxHeaderLine) {
      throw IoError(path, "a Radiance .hdr header line longer than " +
                              std::to_string(kMaxHeaderLine) +
                              " bytes (no empty line ends the header?)");
    }
    if (line->empty() || *line == "\r") break;
    if (parse_resolution(*line)) {
      throw IoError(path, "the Radiance .hdr header has no empty line before its resolution line " +
                              quoted(*line));
    }
    if (line->compare(0, 7, "FORMAT=") == 0) {
      std::string format = line->substr(7);
      while (!format.empty() && std::isspace(static_cast<unsigned char>(format.back())))
        format.pop_back();
      if (format != "32-bit_rle_rgbe" && format != "32-bit_rle_xyze") {
        throw IoError(path, "unsupported Radiance .hdr pixel format " + quoted(format) +
                                " (expected 32-bit_rle_rgbe or 32-bit_rle_xyze)");
      }
      header.xyz = format == "32-bit_rle_xyze";
    }
    // Other variables (EXPOSURE, COLORCORR, PRIMARIES, VIEW, ...) are left out: see
    // docs/hdrtm.md.
  }
  const std::optional<std::string> line = read_line(in, 256);
  if (!line) throw IoError(path, "missing resolution line after the Radiance .hdr header");
  const std::optional<Resolution> resolution = parse_resolution(*line);
  if (!resolution) {
    throw IoError(path, "bad Radiance .hdr resolution line " + quoted(*line) +
                            " (expected two axes such as '-Y 512 +X 768')");
  }
  header.resolution = *resolution;
  return header;
}

// Reads one scanline of `length` RGBE (or XYZE) pixels, 4 bytes each, into `out`, in either
// encoding: run-length encoded per component ("new-style", lengths 8 to 32767, starting 2 2
// followed by the length), or flat pixels among which (1, 1, 1, n) repeats the pixel before
// n times, n shifted by 8 bits more for each repeat in a row ("old-style").
class ScanlineDecoder {
 public:
  ScanlineDecoder(io::ByteReader& in, int length, long long scanlines)
      : in_(in), length_(length), scanlines_(scanlines), rle_(4 * static_cast<size_t>(length)) {}

  void decode(long long scanline, unsigned char* out) {
    scanline_ = scanline;
    int start = 0;
    if (length_ >= kMinRunLengthScanline && length_ <= kMaxRunLengthScanline) {
      unsigned char head[4];
      bytes(head, 4);
      if (head[0] == 2 && head[1] == 2 && !(head[2] & 0x80)) {
        const int said = head[2] << 8 | head[3];
        if (said != length_) {
          corrupt("its run-length header says " + std::to_string(said) + " pixels, the image has " +
                  std::to_string(length_));
        }
        decode_components(out);
        return;
      }
      std::copy(head, head + 4, out);  // an old-style scanline that starts with this pixel
      start = 1;
    }
    decode_flat(out, start);
  }

 private:
  void bytes(unsigned char* out, size_t n) {
    if (!in_.read(out, n)) truncated();
  }
  int byte() {
    const int c = in_.get();
    if (c < 0) truncated();
    return c;
  }
  [[noreturn]] void truncated() const {
    throw IoError(in_.path(),
                  "truncated Radiance .hdr file (scanline " + position() + " ends early)");
  }
  [[noreturn]] void corrupt(const std::string& what) const {
    throw IoError(in_.path(), "corrupt Radiance .hdr data in scanline " + position() + ": " + what);
  }
  std::string position() const {
    return std::to_string(scanline_ + 1) + " of " + std::to_string(scanlines_);
  }

  void decode_components(unsigned char* out) {
    for (int component = 0; component < 4; ++component) {
      unsigned char* plane = rle_.data() + static_cast<size_t>(component) * length_;
      for (int x = 0; x < length_;) {
        const int code = byte();
        if (code == 0) corrupt("a run-length count of 0");
        const bool run = code > 128;
        const int count = run ? code - 128 : code;
        if (count > length_ - x) {
          corrupt(std::string(run ? "a run" : "a literal") + " of " + std::to_string(count) +
                  " at pixel " + std::to_string(x) + " passes its end (" + std::to_string(length_) +
                  " pixels)");
        }
        if (run) {
          std::fill_n(plane + x, count, static_cast<unsigned char>(byte()));
        } else {
          bytes(plane + x, static_cast<size_t>(count));
        }
        x += count;
      }
    }
    for (int x = 0; x < length_; ++x) {
      for (int component = 0; component < 4; ++component)
        out[4 * x + component] = rle_[static_cast<size_t>(component) * length_ + x];
    }
  }

  void decode_flat(unsigned char* out, int x) {
    int shift = 0;
    while (x < length_) {
      unsigned char* p = out + 4 * static_cast<size_t>(x);
      bytes(p, 4);
      if (p[0] == 1 && p[1] == 1 && p[2] == 1) {
        if (x == 0) corrupt("an old-style repeat with no pixel before it");
        if (shift > 24) corrupt("more than four old-style repeats in a row");
        const long long count = static_cast<long long>(p[3]) << shift;
        if (count > length_ - x) {
          corrupt("an old-style repeat of " + std::to_string(count) + " at pixel " +
                  std::to_string(x) + " passes its end (" + std::to_string(length_) + " pixels)");
        }
        for (long long k = 0; k < count; ++k) std::copy(p - 4, p, p + 4 * k);
        x += static_cast<int>(count);
        shift += 8;
      } else {
        ++x;
        shift = 0;
      }
    }
  }

  io::ByteReader& in_;
  int length_;
  long long scanlines_;
  long long scanline_ = 0;
  std::vector<unsigned char> rle_;
};

// RGBE (or XYZE) to float: m 2^(e - 136), exact in float for every e from 1 to 255.
void to_float(const unsigned char* rgbe, int length, bool xyz, float* out) {
  for (int x = 0; x < length; ++x, rgbe += 4, out += 3) {
    if (rgbe[3] == 0) {
      out[0] = out[1] = out[2] = 0.0f;
      continue;
    }
    const int exponent = rgbe[3] - 136;
    float v[3];
    for (int c = 0; c < 3; ++c) v[c] = std::ldexp(static_cast<float>(rgbe[c]), exponent);
    if (!xyz) {
      std::copy(v, v + 3, out);
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      out[c] = static_cast<float>(kXyzToRgb[c][0] * v[0] + kXyzToRgb[c][1] * v[1] +
                                  kXyzToRgb[c][2] * v[2]);
    }
  }
}

// Puts the scanlines, decoded in file order into `scans` (one row each), into the picture's
// own orientation: flips in place, a copy for the transposed (column-major) orders.
Image orient(Image scans, const Resolution& r) {
  const int w = scans.width, h = scans.height;
  auto reverse_rows = [](Image& image) {
    for (int y = 0; y < image.height / 2; ++y) {
      std::swap_ranges(&image.at(0, y), &image.at(0, y) + 3 * static_cast<size_t>(image.width),
                       &image.at(0, image.height - 1 - y));
    }
  };
  auto reverse_within_rows = [](Image& image) {
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width / 2; ++x)
        std::swap_ranges(&image.at(x, y), &image.at(x, y) + 3, &image.at(image.width - 1 - x, y));
    }
  };
  if (r.y_major) {
    // Rows: the first scanline is the top row when y decreases.
    if (!r.y_decreasing) reverse_rows(scans);
    if (r.x_decreasing) reverse_within_rows(scans);
    return scans;
  }
  // Columns: scanline s is column s (from the left unless x decreases), its pixel p is
  // row p from the top when y decreases.
  Image out(h, w, 3);
  for (int s = 0; s < h; ++s) {
    const int x = r.x_decreasing ? h - 1 - s : s;
    for (int p = 0; p < w; ++p) {
      const int y = r.y_decreasing ? p : w - 1 - p;
      std::copy(&scans.at(p, s), &scans.at(p, s) + 3, &out.at(x, y));
    }
  }
  return out;
}

}  // namespace

Image read_radiance_hdr(const std::string& path) {
  io::ByteReader in(path);
  const Header header = read_header(in);
  const Resolution& r = header.resolution;
  check_dimensions(path, r.width, r.height);
  const int length = static_cast<int>(r.y_major ? r.width : r.height);
  const int scanlines = static_cast<int>(r.y_major ? r.height : r.width);
  ScanlineDecoder decoder(in, length, scanlines);
  std::vector<unsigned char> rgbe(4 * static_cast<size_t>(length));
  Image scans(length, 0, 3);
  for (int s = 0; s < scanlines; ++s) {
    decoder.decode(s, rgbe.data());
    io::append_rows(scans, 1, scanlines);
    to_float(rgbe.data(), length, header.xyz, &scans.at(0, s));
  }
  return orient(std::move(scans), r);
}

}  // namespace tonemap
