// A C++ program of libtonemap built against the installed tree alone (install_test.sh): it
// reads an image (tonemap_files, so OpenEXR and libtiff through tonemap.pc) and prints its
// log-average (Eq. 1, tonemap_reference), which must be what the installed hdrtm says.
//   tonemap_consumer IMAGE
#include <cstdio>
#include <exception>

#include "tonemap/io.hpp"
#include "tonemap/statistics.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tonemap_consumer IMAGE\n");
    return 2;
  }
  try {
    const tonemap::ImageStatistics s = tonemap::image_statistics(tonemap::read_image(argv[1]));
    std::printf("%.17g\n", s.log_average);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tonemap_consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
