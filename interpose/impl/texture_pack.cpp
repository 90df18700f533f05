#include "texture_pack.hpp"

#include <algorithm>
#include <cctype>
#include <deque>
#include <filesystem>
#include <mutex>
#include <unordered_map>

#include "log.hpp"
#include "settings.hpp"
#include "tonemap/io.hpp"

namespace hdrshim {

namespace {

struct Entry {
  std::string path;
  bool failed = false;
};

// The images read last: a texture's mipmap levels arrive right after its level 0, and an
// image evicted is read again (a game's pack may hold gigabytes of float pixels).
constexpr size_t kRecentImages = 4;

// "<16 hex digits>.exr" or ".hdr" (either case): the hash it names.
bool hash_of_name(const std::string& name, std::uint64_t& hash) {
  if (name.size() != 20 || name[16] != '.') return false;
  std::string extension = name.substr(17);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (extension != "exr" && extension != "hdr") return false;
  hash = 0;
  for (int i = 0; i < 16; ++i) {
    const char ch = static_cast<char>(std::tolower(static_cast<unsigned char>(name[i])));
    const int digit = ch >= '0' && ch <= '9'   ? ch - '0'
                      : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10
                                               : -1;
    if (digit < 0) return false;
    hash = hash << 4 | static_cast<std::uint64_t>(digit);
  }
  return true;
}

class Pack {
 public:
  Pack() {
    const std::string& dir = settings().texture_pack_dir;
    if (dir.empty()) return;
    std::error_code error;
    size_t other = 0;
    for (const auto& item : std::filesystem::directory_iterator(dir, error)) {
      std::uint64_t hash = 0;
      if (hash_of_name(item.path().filename().string(), hash)) {
        entries_[hash].path = item.path().string();
      } else {
        ++other;
      }
    }
    if (error) {
      log(LogLevel::Warn, "HDRSHIM_TEXTURE_PACK: cannot read the folder " + dir + " (" +
                              error.message() + "); no textures are replaced");
      entries_.clear();
      return;
    }
    log(LogLevel::Info, "HDRSHIM_TEXTURE_PACK: " + std::to_string(entries_.size()) + " images in " +
                            dir +
                            (other ? " (" + std::to_string(other) +
                                         " other files, not named <16 hex digits>.exr or .hdr)"
                                   : ""));
  }

  bool empty() const { return entries_.empty(); }

  bool has(std::uint64_t hash) {
    const std::lock_guard lock(mutex_);
    const auto found = entries_.find(hash);
    return found != entries_.end() && !found->second.failed;
  }

  std::shared_ptr<const PackImage> image(std::uint64_t hash) {
    const std::lock_guard lock(mutex_);  // one read at a time: uploads are rare
    const auto found = entries_.find(hash);
    if (found == entries_.end() || found->second.failed) return nullptr;
    Entry& e = found->second;
    for (const auto& [h, image] : recent_) {
      if (h == hash) return image;
    }
    try {
      auto image = std::make_shared<const PackImage>(read(e.path));
      recent_.emplace_back(hash, image);
      if (recent_.size() > kRecentImages) recent_.pop_front();
      return image;
    } catch (const std::exception& error) {
      e.failed = true;
      log(LogLevel::Warn, "HDRSHIM_TEXTURE_PACK: " + std::string(error.what()) +
                              "; the program's texture is used instead");
      return nullptr;
    }
  }

 private:
  // By the name's extension: a file that is not what it says fails in its reader, which
  // names the problem.
  static PackImage read(const std::string& path) {
    std::string extension = path.substr(path.size() - 3);
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    const bool exr = extension == "exr";  // the index took .exr and .hdr names alone
    const tonemap::Image in = exr ? tonemap::read_exr(path) : tonemap::read_radiance_hdr(path);
    PackImage out{in.width, in.height, std::vector<float>(in.pixels() * 4, 1.0f)};
    for (size_t i = 0; i < in.pixels(); ++i) {
      const float* s = in.pixel(i);
      for (int k = 0; k < std::min(in.channels, 4); ++k) out.rgba[i * 4 + k] = s[k];
    }
    return out;
  }

  std::mutex mutex_;
  std::unordered_map<std::uint64_t, Entry> entries_;
  std::deque<std::pair<std::uint64_t, std::shared_ptr<const PackImage>>> recent_;
};

Pack& pack() {
  static Pack p;
  return p;
}

PackImage half_size(const PackImage& in) {
  PackImage out{std::max(in.width / 2, 1), std::max(in.height / 2, 1), {}};
  out.rgba.resize(static_cast<size_t>(out.width) * out.height * 4);
  const int sx = in.width > 1 ? 2 : 1, sy = in.height > 1 ? 2 : 1;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      for (int k = 0; k < 4; ++k) {
        float sum = 0;
        for (int dy = 0; dy < sy; ++dy) {
          for (int dx = 0; dx < sx; ++dx)
            sum += in.rgba[((static_cast<size_t>(y) * sy + dy) * in.width + x * sx + dx) * 4 + k];
        }
        out.rgba[(static_cast<size_t>(y) * out.width + x) * 4 + k] = sum / (sx * sy);
      }
    }
  }
  return out;
}

}  // namespace

bool pack_has_entries() {
  return !pack().empty();
}

bool pack_has(std::uint64_t hash) {
  return pack().has(hash);
}

std::shared_ptr<const PackImage> pack_image(std::uint64_t hash) {
  try {
    return pack().image(hash);
  } catch (...) {
    return nullptr;
  }
}

PackImage pack_level(const PackImage& image, int level) {
  PackImage out = image;
  for (int i = 0; i < level && (out.width > 1 || out.height > 1); ++i) out = half_size(out);
  return out;
}

}  // namespace hdrshim
