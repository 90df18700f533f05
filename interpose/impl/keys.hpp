// The toggle and cycle keys (HDRSHIM_TOGGLE_KEY, HDRSHIM_CYCLE_KEY), read as MangoHud reads its
// keys: from the keyboard's state on an X connection of our own (XQueryKeymap), at most every
// 10 ms from the frame path, never from the program's events. Programs without libX11 or a
// DISPLAY have no keys.
#pragma once

namespace hdrshim {

struct KeyPresses {
  bool toggle = false;
  bool cycle = false;
};

// The keys pressed since the last call (a press counts once, when it goes down).
KeyPresses poll_keys();

// Whether the toggle key has switched tone mapping off (pass-through).
bool toggled_off();

}  // namespace hdrshim
