// Helpers shared by the tests: temporary folders, running commands, synthetic images.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tonemap/raster.hpp"

namespace test {

// The repository's real HDR images.
std::string data_path(const std::string& relative);
// The hdrtm binary under test.
std::string hdrtm_path();

// A fresh folder, removed with its contents when the object goes.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command line, capturing its output.
CommandResult run(const std::string& command_line);
// Quotes one argument for the shell.
std::string quote(const std::string& argument);

// Whether a program is on PATH.
bool have_program(const std::string& name);

// An RGB image whose pixels are f(x, y) -> luminance-neutral grey.
tonemap::Image grey_image(int width, int height, const std::function<float(int, int)>& value);

// An OpenEXR file with these float channels (any names, e.g. {"R", "G", "Z"}), all 1.0.
void write_exr_channels(const std::string& path, int width, int height,
                        const std::vector<std::string>& names);

std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& contents);

}  // namespace test
