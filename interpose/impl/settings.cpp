#include "settings.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "log.hpp"

namespace hdrshim {

namespace {

std::optional<double> parse_number(const std::string& text) {
  if (text == "inf" || text == "infinity") return std::numeric_limits<double>::infinity();
  if (text.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || *end != '\0' || std::isnan(v)) return std::nullopt;
  return v;
}

std::optional<long long> parse_integer(const std::string& text) {
  if (text.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return std::nullopt;
  return v;
}

// Quotes a value for a message, with non-printable bytes escaped.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (unsigned char c : text.substr(0, 80)) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* digits = "0123456789abcdef";
      out += "\\x";
      out += digits[c >> 4];
      out += digits[c & 15];
    }
  }
  return out + (text.size() > 80 ? "...'" : "'");
}

// Applies HDRSHIM_<name> with `apply`, which throws std::invalid_argument (with the range) on
// a bad value; then the default stays and one warning says so.
void read(const char* name, const std::string& default_text,
          const std::function<void(const std::string&)>& apply) {
  const char* value = std::getenv(name);
  if (!value) return;
  try {
    apply(value);
  } catch (const std::invalid_argument& e) {
    log(LogLevel::Warn, std::string(name) + "=" + quoted(value) + " is invalid (" + e.what() +
                            "); using the default " + default_text);
  }
}

double number(const std::string& text, const char* range) {
  const auto v = parse_number(text);
  if (!v) throw std::invalid_argument(std::string("not a number; expected ") + range);
  return *v;
}

template <typename Params>
void checked(Params& target, const std::function<void(Params&)>& change) {
  Params candidate = target;
  change(candidate);
  candidate.validate();
  target = candidate;
}

LogLevel parse_level(const std::string& text) {
  if (text == "off" || text == "none") return LogLevel::Off;
  if (text == "error") return LogLevel::Error;
  if (text == "warn" || text == "warning") return LogLevel::Warn;
  if (text == "info") return LogLevel::Info;
  if (text == "debug") return LogLevel::Debug;
  throw std::invalid_argument("expected off, error, warn, info or debug[:FILE]");
}

void configure_logging() {
  const char* value = std::getenv("HDRSHIM_LOG");
  if (!value) return;
  const std::string text = value;
  const size_t colon = text.find(':');
  try {
    configure_log(parse_level(text.substr(0, colon)),
                  colon == std::string::npos ? "" : text.substr(colon + 1));
  } catch (const std::invalid_argument& e) {
    log(LogLevel::Warn, "HDRSHIM_LOG=" + quoted(text) + " is invalid (" + e.what() +
                            "); using the default warn:stderr");
  }
}

Settings parse() {
  configure_logging();
  Settings s;
  read("HDRSHIM", "1 (on)", [&](const std::string& v) {
    if (v == "0" || v == "off" || v == "false" || v == "no") {
      s.enabled = false;
    } else if (!(v == "1" || v == "on" || v == "true" || v == "yes")) {
      throw std::invalid_argument("expected 0 or 1");
    }
  });
  using tonemap::ToneMapParams;
  read("HDRSHIM_KEY", "0.18", [&](const std::string& v) {
    checked<ToneMapParams>(s.params, [&](ToneMapParams& p) { p.key = number(v, "> 0"); });
  });
  read("HDRSHIM_ZONES", "0", [&](const std::string& v) {
    if (v == "auto") {
      s.params.set_zones(v);
      return;
    }
    const auto z = parse_integer(v);
    if (!z || *z < 0 || *z > tonemap::kMaxZones)
      throw std::invalid_argument("expected an integer from 0 to 8, or auto");
    s.params.zones = static_cast<int>(*z);
  });
  read("HDRSHIM_ZONE_TOLERANCE", "0.00392 (1/255)", [&](const std::string& v) {
    checked<ToneMapParams>(s.params,
                           [&](ToneMapParams& p) { p.zone_tolerance = number(v, "in (0, 1]"); });
  });
  read("HDRSHIM_EPSILON", "0.05", [&](const std::string& v) {
    checked<ToneMapParams>(s.params, [&](ToneMapParams& p) { p.epsilon = number(v, "> 0"); });
  });
  read("HDRSHIM_PHI", "8", [&](const std::string& v) {
    checked<ToneMapParams>(s.params, [&](ToneMapParams& p) { p.phi = number(v, ">= 0"); });
  });
  read("HDRSHIM_SATURATION", "0.6", [&](const std::string& v) {
    checked<ToneMapParams>(s.params, [&](ToneMapParams& p) { p.saturation = number(v, "0 to 1"); });
  });
  read("HDRSHIM_WHITE", "inf", [&](const std::string& v) {
    checked<ToneMapParams>(s.params, [&](ToneMapParams& p) { p.white = tonemap::White::parse(v); });
  });
  using tonemap::AdaptationParams;
  read("HDRSHIM_TAU_UP", "0.1", [&](const std::string& v) {
    checked<AdaptationParams>(s.adaptation,
                              [&](AdaptationParams& a) { a.tau_up = number(v, "seconds >= 0"); });
  });
  read("HDRSHIM_TAU_DOWN", "0.4", [&](const std::string& v) {
    checked<AdaptationParams>(s.adaptation,
                              [&](AdaptationParams& a) { a.tau_down = number(v, "seconds >= 0"); });
  });
  read("HDRSHIM_DT_MAX", "0.1", [&](const std::string& v) {
    checked<AdaptationParams>(
        s.adaptation, [&](AdaptationParams& a) { a.dt_max = number(v, "seconds > 0 or inf"); });
  });
  read("HDRSHIM_DT", "the time between swaps", [&](const std::string& v) {
    const double dt = number(v, "seconds, finite and >= 0");
    if (!std::isfinite(dt) || dt < 0) throw std::invalid_argument("expected finite seconds >= 0");
    s.fixed_dt = dt;
  });
  read("HDRSHIM_PRECISION", "fp16", [&](const std::string& v) {
    if (v == "fp16") {
      s.precision = tonemap::gpu::Precision::Fp16;
    } else if (v == "fp32") {
      s.precision = tonemap::gpu::Precision::Fp32;
    } else {
      throw std::invalid_argument("expected fp16 or fp32");
    }
  });
  read("HDRSHIM_BLUR", "exact", [&](const std::string& v) {
    if (v == "exact") {
      s.blur = tonemap::gpu::BlurMethod::Exact;
    } else if (v == "pyramid") {
      s.blur = tonemap::gpu::BlurMethod::Pyramid;
    } else {
      throw std::invalid_argument("expected exact or pyramid");
    }
  });
  read("HDRSHIM_INPUT", "auto", [&](const std::string& v) {
    if (v == "auto") {
      s.input = InputEncoding::Auto;
    } else if (v == "linear") {
      s.input = InputEncoding::Linear;
    } else if (v == "srgb") {
      s.input = InputEncoding::Srgb;
    } else {
      throw std::invalid_argument("expected auto, linear or srgb");
    }
  });
  read("HDRSHIM_DITHER", "1", [&](const std::string& v) {
    if (v != "0" && v != "1") throw std::invalid_argument("expected 0 or 1");
    s.dither = v == "1";
  });
  read("HDRSHIM_CAPTURE_DIR", "none (no capture)", [&](const std::string& v) {
    if (v.empty()) throw std::invalid_argument("empty");
    s.capture_dir = v;
  });
  read("HDRSHIM_CAPTURE_FRAMES", "all", [&](const std::string& v) {
    const auto set = FrameSet::parse(v);
    if (!set) throw std::invalid_argument("expected frame numbers and ranges like 0,5,10-20,100-");
    s.capture_frames = *set;
  });
  read("HDRSHIM_STATS", "none", [&](const std::string& v) {
    if (v.empty()) throw std::invalid_argument("empty");
    s.stats_path = v;
  });
  read("HDRSHIM_OSMESA_FRAME", "finish", [&](const std::string& v) {
    OsmesaTriggers t{false, false, false};
    std::stringstream items(v);
    std::string item;
    while (std::getline(items, item, ',')) {
      if (item == "finish") {
        t.finish = true;
      } else if (item == "flush") {
        t.flush = true;
      } else if (item == "makecurrent") {
        t.make_current = true;
      } else {
        throw std::invalid_argument("expected a list of finish, flush and makecurrent");
      }
    }
    s.osmesa = t;
  });
  read("HDRSHIM_EXCLUDE", "none", [&](const std::string& v) {
    std::stringstream items(v);
    std::string item;
    while (std::getline(items, item, ',')) {
      if (!item.empty()) s.exclude.push_back(item);
    }
    if (s.exclude.empty()) throw std::invalid_argument("expected program names, comma-separated");
  });
  read("HDRSHIM_MIN_SIZE", "0x0", [&](const std::string& v) {
    const size_t x = v.find('x');
    const auto w = parse_integer(v.substr(0, x));
    const auto h = x == std::string::npos ? std::nullopt : parse_integer(v.substr(x + 1));
    if (!w || !h || *w < 0 || *h < 0 || *w > 65536 || *h > 65536)
      throw std::invalid_argument("expected WxH, for example 64x64");
    s.min_width = static_cast<int>(*w);
    s.min_height = static_cast<int>(*h);
  });
  read("HDRSHIM_WINDOW_TITLE", "*", [&](const std::string& v) {
    if (v.empty()) throw std::invalid_argument("expected a title pattern, for example 'Quake*'");
    s.window_title = v;
  });
  read("HDRSHIM_FAULT", "none", [&](const std::string& v) {
    if (v == "private-context") {
      s.fault = Fault::PrivateContext;
    } else if (v == "framebuffer") {
      s.fault = Fault::Framebuffer;
    } else if (v == "pipeline") {
      s.fault = Fault::Pipeline;
    } else if (v == "present") {
      s.fault = Fault::Present;
    } else {
      throw std::invalid_argument("expected private-context, framebuffer, pipeline or present");
    }
  });
  if (s.enabled && !s.exclude.empty()) {
    // The program's name as the kernel knows it (its executable's file name, 15 characters).
    std::string name;
    if (FILE* f = std::fopen("/proc/self/comm", "r")) {
      char text[64] = {};
      if (std::fgets(text, sizeof text, f)) name = text;
      std::fclose(f);
      while (!name.empty() && (name.back() == '\n' || name.back() == '\r')) name.pop_back();
    }
    for (const std::string& excluded : s.exclude) {
      if (name == excluded.substr(0, 15)) {
        s.enabled = false;
        log(LogLevel::Info, "HDRSHIM_EXCLUDE names " + name + ": passing everything through");
      }
    }
  }
  return s;
}

}  // namespace

std::optional<FrameSet> FrameSet::parse(const std::string& text) {
  if (text == "all") return all();
  std::vector<std::pair<long long, long long>> ranges;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const size_t dash = item.find('-');
    const auto first = parse_integer(item.substr(0, dash));
    if (!first || *first < 0) return std::nullopt;
    long long last = *first;
    if (dash != std::string::npos) {
      const std::string rest = item.substr(dash + 1);
      if (rest.empty()) {
        last = -1;
      } else {
        const auto l = parse_integer(rest);
        if (!l || *l < *first) return std::nullopt;
        last = *l;
      }
    }
    ranges.emplace_back(*first, last);
  }
  if (ranges.empty()) return std::nullopt;
  return FrameSet(std::move(ranges));
}

bool FrameSet::contains(long long frame) const {
  for (const auto& [first, last] : ranges_) {
    if (frame >= first && (last < 0 || frame <= last)) return true;
  }
  return false;
}

const Settings& settings() {
  static const Settings s = parse();
  return s;
}

}  // namespace hdrshim
