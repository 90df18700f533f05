#include "keys.hpp"

#include <X11/Xlib.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

#include "log.hpp"
#include "real.hpp"
#include "settings.hpp"

namespace hdrshim {

namespace {

using OpenDisplay = Display* (*)(const char*);
using StringToKeysym = KeySym (*)(const char*);
using KeysymToKeycode = KeyCode (*)(Display*, KeySym);
using QueryKeymap = int (*)(Display*, char[32]);

struct Keys {
  std::mutex mutex;
  bool opened = false;
  Display* display = nullptr;
  QueryKeymap query = nullptr;
  KeyCode toggle = 0, cycle = 0;
  bool toggle_down = false, cycle_down = false;
  std::chrono::steady_clock::time_point last{};
  std::atomic<bool> off{false};
};

Keys& keys() {
  static Keys* k = new Keys;  // never destroyed: hooks may run during exit
  return *k;
}

// The key code of `name`, 0 for "none" or a name X does not know (said once).
KeyCode code_of(Display* display, StringToKeysym to_keysym, KeysymToKeycode to_keycode,
                const std::string& name, const char* variable) {
  if (name == "none") return 0;
  const KeySym keysym = to_keysym(name.c_str());
  const KeyCode code = keysym == NoSymbol ? 0 : to_keycode(display, keysym);
  if (code == 0)
    log_once(LogLevel::Warn, variable,
             std::string(variable) + ": no key named '" + name + "' on this keyboard; no key");
  return code;
}

// Our own connection, the first time: the program's is the program's to use.
void open(Keys& k) {
  k.opened = true;
  const Settings& s = settings();
  if (s.toggle_key == "none" && s.cycle_key == "none") return;
  const auto open_display = REAL_AS(OpenDisplay, XOpenDisplay);
  const auto to_keysym = REAL_AS(StringToKeysym, XStringToKeysym);
  const auto to_keycode = REAL_AS(KeysymToKeycode, XKeysymToKeycode);
  k.query = REAL_AS(QueryKeymap, XQueryKeymap);
  if (!open_display || !to_keysym || !to_keycode || !k.query) return;  // no libX11 here
  {
    const RealCall call;
    k.display = open_display(nullptr);
  }
  if (!k.display) return;
  k.toggle = code_of(k.display, to_keysym, to_keycode, s.toggle_key, "HDRSHIM_TOGGLE_KEY");
  k.cycle = code_of(k.display, to_keysym, to_keycode, s.cycle_key, "HDRSHIM_CYCLE_KEY");
}

bool down(const char map[32], KeyCode code) {
  return code != 0 && (map[code / 8] >> (code % 8)) & 1;
}

}  // namespace

KeyPresses poll_keys() {
  Keys& k = keys();
  const std::unique_lock lock(k.mutex, std::try_to_lock);
  if (!lock.owns_lock()) return {};
  if (!k.opened) open(k);
  if (!k.display || (!k.toggle && !k.cycle)) return {};
  const auto now = std::chrono::steady_clock::now();
  if (now - k.last < std::chrono::milliseconds(10)) return {};
  k.last = now;
  char map[32] = {};
  {
    const RealCall call;
    k.query(k.display, map);
  }
  KeyPresses presses;
  const bool toggle = down(map, k.toggle), cycle = down(map, k.cycle);
  presses.toggle = toggle && !k.toggle_down;
  presses.cycle = cycle && !k.cycle_down;
  k.toggle_down = toggle;
  k.cycle_down = cycle;
  if (presses.toggle) {
    const bool off = !k.off.load();
    k.off.store(off);
    log(LogLevel::Info, off ? "the toggle key: pass-through" : "the toggle key: tone mapping");
  }
  return presses;
}

bool toggled_off() {
  return keys().off.load(std::memory_order_relaxed);
}

}  // namespace hdrshim
