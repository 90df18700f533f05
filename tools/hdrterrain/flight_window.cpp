#include "flight_window.hpp"

#include <X11/XKBlib.h>
#include <X11/keysym.h>

#include <algorithm>
#include <cstdio>

namespace hdrterrain {

using terrain::render::Camera;
using terrain::render::FlightInput;

void print_flight_controls() {
  std::printf(
      "interactive flight: W/S or Up/Down forward/back, A/D or Left/Right sideways, E/Q or "
      "Page Up/Down up/down, mouse drag (button 1) or I/K/J/L look, +/- speed, P or Return print "
      "the camera as a keyframe, Esc quit\n");
  std::fflush(stdout);
}

FlightWindow::FlightWindow(Display* display, Window window, terrain::render::Flight flight,
                           double dt)
    : display_(display),
      window_(window),
      flight_(std::move(flight)),
      dt_(dt),
      last_frame_(std::chrono::steady_clock::now()) {
  XSelectInput(display_, window_,
               StructureNotifyMask | KeyPressMask | KeyReleaseMask | ButtonPressMask |
                   ButtonReleaseMask | Button1MotionMask | FocusChangeMask);
  Atom atom = XInternAtom(display_, "WM_DELETE_WINDOW", False);
  XSetWMProtocols(display_, window_, &atom, 1);
  delete_atom_ = atom;
  // A held key repeats as presses only, not release-press pairs that would stop the motion.
  XkbSetDetectableAutoRepeat(display_, True, nullptr);
}

std::optional<Camera> FlightWindow::next() {
  FlightInput in;
  int keyframes = 0;
  // Keys pressed since the last frame count for it even if released already: a tap moves a
  // frame's step however long the frame took.
  std::set<unsigned long> pressed;
  while (XPending(display_)) {
    XEvent e;
    XNextEvent(display_, &e);
    switch (e.type) {
      case KeyPress: {
        const KeySym k = XLookupKeysym(&e.xkey, 0);
        if (k == XK_Escape) return std::nullopt;
        if (k == XK_plus || k == XK_equal || k == XK_KP_Add) ++in.speed_steps;
        if (k == XK_minus || k == XK_KP_Subtract) --in.speed_steps;
        if (k == XK_p || k == XK_Return) ++keyframes;
        held_.insert(k);
        pressed.insert(k);
        break;
      }
      case KeyRelease:
        held_.erase(XLookupKeysym(&e.xkey, 0));
        break;
      case FocusOut:  // the key releases go elsewhere now
        held_.clear();
        dragging_ = false;
        break;
      case ButtonPress:
        if (e.xbutton.button == Button1) {
          dragging_ = true;
          last_x_ = e.xbutton.x, last_y_ = e.xbutton.y;
        }
        break;
      case ButtonRelease:
        if (e.xbutton.button == Button1) dragging_ = false;
        break;
      case MotionNotify:
        if (dragging_) {
          in.drag_x += e.xmotion.x - last_x_, in.drag_y += e.xmotion.y - last_y_;
          last_x_ = e.xmotion.x, last_y_ = e.xmotion.y;
        }
        break;
      case ConfigureNotify:  // resized: the next frame's camera (and so its viewport) follows
        if (e.xconfigure.width != flight_.camera().width ||
            e.xconfigure.height != flight_.camera().height) {
          flight_.resize(e.xconfigure.width, e.xconfigure.height);
          std::printf("window %dx%d\n", flight_.camera().width, flight_.camera().height);
          std::fflush(stdout);
        }
        break;
      case ClientMessage:
        if (static_cast<unsigned long>(e.xclient.data.l[0]) == delete_atom_) return std::nullopt;
        break;
    }
  }
  const auto down = [&](KeySym a, KeySym b) {
    return int(held_.count(a) || held_.count(b) || pressed.count(a) || pressed.count(b));
  };
  in.forward = down(XK_w, XK_Up) - down(XK_s, XK_Down);
  in.right = down(XK_d, XK_Right) - down(XK_a, XK_Left);
  in.up = down(XK_e, XK_Page_Up) - down(XK_q, XK_Page_Down);
  in.turn_left = down(XK_j, XK_j) - down(XK_l, XK_l);
  in.look_up = down(XK_i, XK_i) - down(XK_k, XK_k);

  const auto now = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(now - last_frame_).count();
  last_frame_ = now;
  flight_.step(in, dt_ > 0 ? dt_ : std::min(wall, 0.1));
  for (int i = 0; i < keyframes; ++i) {
    std::printf("keyframe %s speed %g extents/s\n", flight_.keyframe().c_str(), flight_.speed());
  }
  if (keyframes > 0) std::fflush(stdout);
  return flight_.camera();
}

}  // namespace hdrterrain
