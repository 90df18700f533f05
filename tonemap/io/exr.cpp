// OpenEXR through the OpenEXR library: any single-part flat file, scanline or tiled, any
// compression; float output.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputPart.h>
#include <ImfMultiPartInputFile.h>
#include <ImfOutputFile.h>
#include <ImfPartType.h>
#include <ImfRgbaFile.h>
#include <ImfThreading.h>

#include <algorithm>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/growing_image.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

namespace {

void use_all_cores() {
  static std::once_flag once;
  std::call_once(once, [] {
    Imf::setGlobalThreadCount(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  });
}

std::string channel_names(const Imf::ChannelList& channels) {
  std::string names;
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    names += (names.empty() ? "" : ", ") + std::string(it.name());
  }
  return names.empty() ? "none" : names;
}

struct Window {
  int min_x, min_y;
  int width, height;
};

Window data_window(const std::string& path, const Imf::Header& header) {
  const Imath::Box2i& dw = header.dataWindow();
  const long long w = static_cast<long long>(dw.max.x) - dw.min.x + 1;
  const long long h = static_cast<long long>(dw.max.y) - dw.min.y + 1;
  check_dimensions(path, w, h);
  return {dw.min.x, dw.min.y, static_cast<int>(w), static_cast<int>(h)};
}

// Luminance/chroma files (Y, RY, BY, stored subsampled and always as half) through the
// library's RGBA interface, which reconstructs RGB.
Image read_luminance_chroma(const std::string& path, bool alpha) {
  Imf::RgbaInputFile file(path.c_str());
  const Window win = data_window(path, file.header());
  std::vector<Imf::Rgba> pixels(static_cast<size_t>(win.width) * win.height);
  file.setFrameBuffer(pixels.data() - win.min_x - static_cast<size_t>(win.min_y) * win.width, 1,
                      win.width);
  file.readPixels(win.min_y, win.min_y + win.height - 1);
  Image image(win.width, win.height, alpha ? 4 : 3);
  for (size_t i = 0; i < pixels.size(); ++i) {
    float* p = image.pixel(i);
    p[0] = pixels[i].r;
    p[1] = pixels[i].g;
    p[2] = pixels[i].b;
    if (alpha) p[3] = pixels[i].a;
  }
  return image;
}

Image read_flat_part(const std::string& path, Imf::MultiPartInputFile& file) {
  const Imf::Header& header = file.header(0);
  const Imf::ChannelList& channels = header.channels();
  auto has = [&](const char* name) { return channels.findChannel(name) != nullptr; };
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    const bool chroma = std::string(it.name()) == "RY" || std::string(it.name()) == "BY";
    if (!chroma && (it.channel().xSampling != 1 || it.channel().ySampling != 1)) {
      throw IoError(path, "channel '" + std::string(it.name()) +
                              "' is subsampled, which is only supported for RY/BY chroma");
    }
  }
  const bool rgb = has("R") && has("G") && has("B");
  const bool grey = has("Y");
  const bool alpha = has("A");
  if (!rgb && grey && (has("RY") || has("BY"))) {
    return read_luminance_chroma(path, alpha);
  }
  if (!rgb && !grey) {
    throw IoError(path, "unsupported channel layout (channels: " + channel_names(channels) +
                            "); expected R, G, B or Y, with optional A");
  }

  const Window win = data_window(path, header);
  const int out_channels = alpha ? 4 : 3;
  Image image(win.width, 0, out_channels);
  const size_t x_stride = sizeof(float) * out_channels;
  const size_t y_stride = x_stride * win.width;
  Imf::InputPart part(file, 0);
  // Bands of rows, appended as they arrive (growing_image.hpp).
  constexpr int kBand = 256;
  for (int y0 = 0; y0 < win.height; y0 += kBand) {
    const int rows = std::min(kBand, win.height - y0);
    io::append_rows(image, rows, win.height);
    char* base = reinterpret_cast<char*>(image.data.data()) -
                 static_cast<ptrdiff_t>(win.min_x) * x_stride -
                 static_cast<ptrdiff_t>(win.min_y) * y_stride;
    Imf::FrameBuffer frame;
    auto slice = [&](const char* name, int offset) {
      frame.insert(name, Imf::Slice(Imf::FLOAT, base + offset * sizeof(float), x_stride, y_stride,
                                    1, 1, 0.0));
    };
    if (rgb) {
      slice("R", 0);
      slice("G", 1);
      slice("B", 2);
    } else {
      slice("Y", 0);
    }
    if (alpha) slice("A", 3);
    part.setFrameBuffer(frame);
    part.readPixels(win.min_y + y0, win.min_y + y0 + rows - 1);
  }
  if (!rgb) {
    for (size_t i = 0; i < image.pixels(); ++i)
      image.pixel(i)[1] = image.pixel(i)[2] = image.pixel(i)[0];
  }
  return image;
}

}  // namespace

Image read_exr(const std::string& path) {
  use_all_cores();
  try {
    Imf::MultiPartInputFile file(path.c_str());
    if (file.parts() != 1) {
      throw IoError(path, "multi-part OpenEXR files are not supported (this one has " +
                              std::to_string(file.parts()) + " parts)");
    }
    const Imf::Header& header = file.header(0);
    if (header.hasType() && Imf::isDeepData(header.type())) {
      throw IoError(path, "deep OpenEXR images are not supported");
    }
    return read_flat_part(path, file);
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot read OpenEXR file: ") + e.what());
  }
}

void write_exr(const std::string& path, const Image& image) {
  check_dimensions(path, image.width, image.height);
  if (image.channels != 3 && image.channels != 4) {
    throw IoError(path, "OpenEXR output needs an RGB or RGBA image");
  }
  use_all_cores();
  io::write_atomically(path, [&](const std::string& temporary) {
    try {
      Imf::Header header(image.width, image.height);
      header.compression() = Imf::ZIP_COMPRESSION;
      const char* names[] = {"R", "G", "B", "A"};
      Imf::FrameBuffer frame;
      const size_t x_stride = sizeof(float) * image.channels;
      for (int c = 0; c < image.channels; ++c) {
        header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        frame.insert(
            names[c],
            Imf::Slice(Imf::FLOAT,
                       const_cast<char*>(reinterpret_cast<const char*>(image.data.data() + c)),
                       x_stride, x_stride * image.width));
      }
      Imf::OutputFile file(temporary.c_str(), header);
      file.setFrameBuffer(frame);
      file.writePixels(image.height);
    } catch (const std::exception& e) {
      throw IoError(path, std::string("cannot write OpenEXR file: ") + e.what());
    }
  });
}

}  // namespace tonemap
