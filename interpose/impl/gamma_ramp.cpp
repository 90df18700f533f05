#include "gamma_ramp.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <utility>

#include "hooks_internal.hpp"
#include "log.hpp"
#include "settings.hpp"

namespace hdrshim {

namespace {

// What the program set, per screen (XF86VidMode) or CRTC (XRandR) of a display connection,
// so that reading it back gives what it set there.
enum class Api { VidMode, Randr };
struct Key {
  const void* display;
  Api api;
  unsigned long id;
  auto operator<=>(const Key&) const = default;
};
struct Recorded {
  tonemap::GammaRamp ramp;
  XF86VidModeGamma gamma{1.0f, 1.0f, 1.0f};  // XF86VidModeGetGamma's answer
};

struct Ramps {
  std::mutex mutex;
  std::map<Key, Recorded> by_key;
  tonemap::GammaRamp last;
  std::uint64_t generation = 0;
};

Ramps& ramps() {
  static Ramps* r = new Ramps;  // never destroyed: hooks may run during exit
  return *r;
}

// Whether the program's ramps are ours to keep (else they go to the screen).
bool keeping() {
  const Settings& s = settings();
  return s.enabled && s.gamma_ramp != GammaRampMode::Pass && !RealCall::active();
}

bool valid_size(int n) {
  return n >= 2 && n <= 65536;
}

void record(const Key& key, tonemap::GammaRamp ramp, const XF86VidModeGamma* gamma) {
  Ramps& r = ramps();
  const std::lock_guard lock(r.mutex);
  Recorded& entry = r.by_key[key];
  entry.gamma = gamma ? *gamma : XF86VidModeGamma{1.0f, 1.0f, 1.0f};
  r.last = ramp;
  entry.ramp = std::move(ramp);
  ++r.generation;
  static bool said = false;
  if (!said) {
    said = true;
    log(LogLevel::Info, settings().gamma_ramp == GammaRampMode::Input
                            ? "the program set a gamma ramp: its picture is read through it, "
                              "the screen's ramp is left alone"
                            : "the program set a gamma ramp: ignored (HDRSHIM_GAMMA_RAMP=ignore)");
  }
}

const Recorded* find(const Key& key) {
  Ramps& r = ramps();
  const auto it = r.by_key.find(key);
  return it == r.by_key.end() ? nullptr : &it->second;
}

tonemap::GammaRamp from_arrays(int n, const unsigned short* red, const unsigned short* green,
                               const unsigned short* blue) {
  tonemap::GammaRamp ramp;
  ramp.red.assign(red, red + n);
  ramp.green.assign(green, green + n);
  ramp.blue.assign(blue, blue + n);
  return ramp;
}

void to_arrays(const tonemap::GammaRamp& ramp, unsigned short* red, unsigned short* green,
               unsigned short* blue) {
  std::copy(ramp.red.begin(), ramp.red.end(), red);
  std::copy(ramp.green.begin(), ramp.green.end(), green);
  std::copy(ramp.blue.begin(), ramp.blue.end(), blue);
}

// The X server refuses exponents outside [0.1, 10].
bool valid_gamma(const XF86VidModeGamma& g) {
  const auto in_range = [](float e) { return e >= 0.1f && e <= 10.0f; };
  return in_range(g.red) && in_range(g.green) && in_range(g.blue);
}

}  // namespace

std::uint64_t program_ramp_generation() {
  Ramps& r = ramps();
  const std::lock_guard lock(r.mutex);
  return r.generation;
}

tonemap::GammaRamp program_ramp() {
  Ramps& r = ramps();
  const std::lock_guard lock(r.mutex);
  return r.last;
}

Bool hook_XF86VidModeSetGammaRamp(Display* d, int screen, int n, unsigned short* red,
                                  unsigned short* green, unsigned short* blue) {
  if (!keeping() || !valid_size(n) || !red || !green || !blue)
    return REAL(XF86VidModeSetGammaRamp)(d, screen, n, red, green, blue);
  record({d, Api::VidMode, static_cast<unsigned long>(screen)}, from_arrays(n, red, green, blue),
         nullptr);
  return True;
}

Bool hook_XF86VidModeGetGammaRamp(Display* d, int screen, int n, unsigned short* red,
                                  unsigned short* green, unsigned short* blue) {
  if (keeping() && red && green && blue) {
    Ramps& r = ramps();
    const std::lock_guard lock(r.mutex);
    const Recorded* entry = find({d, Api::VidMode, static_cast<unsigned long>(screen)});
    if (entry && entry->ramp.size() == n) {
      to_arrays(entry->ramp, red, green, blue);
      return True;
    }
  }
  return REAL(XF86VidModeGetGammaRamp)(d, screen, n, red, green, blue);
}

Bool hook_XF86VidModeSetGamma(Display* d, int screen, XF86VidModeGamma* gamma) {
  // Exponents the server refuses go to it, so that the program gets its refusal.
  if (!keeping() || !gamma || !valid_gamma(*gamma))
    return REAL(XF86VidModeSetGamma)(d, screen, gamma);
  record({d, Api::VidMode, static_cast<unsigned long>(screen)},
         tonemap::GammaRamp::from_gamma(gamma->red, gamma->green, gamma->blue), gamma);
  return True;
}

Bool hook_XF86VidModeGetGamma(Display* d, int screen, XF86VidModeGamma* gamma) {
  if (keeping() && gamma) {
    Ramps& r = ramps();
    const std::lock_guard lock(r.mutex);
    if (const Recorded* entry = find({d, Api::VidMode, static_cast<unsigned long>(screen)})) {
      *gamma = entry->gamma;
      return True;
    }
  }
  return REAL(XF86VidModeGetGamma)(d, screen, gamma);
}

void hook_XRRSetCrtcGamma(Display* d, RRCrtc crtc, XRRCrtcGamma* gamma) {
  if (!keeping() || !gamma || !valid_size(gamma->size) || !gamma->red || !gamma->green ||
      !gamma->blue)
    return REAL(XRRSetCrtcGamma)(d, crtc, gamma);
  record({d, Api::Randr, crtc}, from_arrays(gamma->size, gamma->red, gamma->green, gamma->blue),
         nullptr);
}

XRRCrtcGamma* hook_XRRGetCrtcGamma(Display* d, RRCrtc crtc) {
  if (keeping()) {
    // Allocated by libXrandr itself, so that the program's XRRFreeGamma frees it.
    auto allocate = REAL_AS(XRRCrtcGamma * (*)(int), XRRAllocGamma);
    Ramps& r = ramps();
    const std::lock_guard lock(r.mutex);
    const Recorded* entry = find({d, Api::Randr, crtc});
    if (entry && allocate) {
      XRRCrtcGamma* copy = allocate(entry->ramp.size());
      if (copy) {
        to_arrays(entry->ramp, copy->red, copy->green, copy->blue);
        return copy;
      }
    }
  }
  return REAL(XRRGetCrtcGamma)(d, crtc);
}

}  // namespace hdrshim
