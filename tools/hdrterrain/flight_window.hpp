// `hdrterrain render --window --path interactive`: the window's keys and mouse fly the camera
// (terrain/render/flight.hpp). docs/terrain.md "Interactive flight" lists the controls.
#pragma once

#include <X11/Xlib.h>
// X.h names a query class of XQueryBestSize TileShape, which would rename the pager's struct.
#undef TileShape

#include <chrono>
#include <optional>
#include <set>

#include "render/flight.hpp"

namespace hdrterrain {

class FlightWindow {
 public:
  // `dt` seconds a frame, or 0: the wall clock's time since the last frame (at most 0.1 s, so
  // that a stall does not throw the camera far).
  FlightWindow(Display* display, Window window, terrain::render::Flight flight, double dt);
  // Every pending event, then a step: the frame's camera, or nothing once the user quit (Esc,
  // or the window closed). The camera is printed as a keyframe for every press of P or Return;
  // a resized window's size (ConfigureNotify) is the camera's from then on, printed as
  // "window WxH".
  std::optional<terrain::render::Camera> next();

 private:
  Display* display_;
  Window window_;
  terrain::render::Flight flight_;
  double dt_;
  unsigned long delete_atom_;
  std::set<unsigned long> held_;  // KeySyms
  bool dragging_ = false;
  int last_x_ = 0, last_y_ = 0;
  std::chrono::steady_clock::time_point last_frame_;
};

void print_flight_controls();

}  // namespace hdrterrain
