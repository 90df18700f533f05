// Interactive flight: the camera moved by held keys and turned by mouse drags or keys, at a
// speed in units of the data set's extent, kept above the ground. X- and GL-free: the window's
// event pump (tools/hdrterrain/flight_window.cpp) fills a FlightInput a frame.
#pragma once

#include <string>

#include "render/camera.hpp"
#include "render/mesh_set.hpp"

namespace terrain::render {

// What the user asks of one step. Each axis −1, 0 or 1.
struct FlightInput {
  int forward = 0;                 // along the view (pitch included); −1 backwards
  int right = 0;                   // sideways, level
  int up = 0;                      // along the world's z
  int turn_left = 0, look_up = 0;  // by keys, at kTurnRate
  double drag_x = 0, drag_y = 0;   // pixels the mouse was dragged right and down since the last
  int speed_steps = 0;             // doublings (negative: halvings) of the speed
};

class Flight {
 public:
  static constexpr double kDefaultSpeed = 0.05;  // extents a second: 20 s across the data set
  static constexpr double kTurnRate = 1.0;       // radians a second (57°/s)
  static constexpr double kClearance = 2.0;      // metres above the ground at least

  // Starts at `start` (its size, field of view and far plane are kept).
  Flight(const MeshSet& meshes, const Camera& start, double speed = kDefaultSpeed);

  // Advances by `dt` seconds. A drag turns by the field of view per window height (the ground
  // follows the mouse), whatever dt is.
  void step(const FlightInput& input, double dt);

  // The window's new size in pixels: the projection's aspect, the drag's turn per pixel and the
  // selection's τ in pixels follow it through the camera.
  void resize(int width, int height);

  const Camera& camera() const { return camera_; }
  double speed() const { return speed_; }    // extents a second
  double extent() const { return extent_; }  // metres: the data set's larger side
  // The camera as camera_path.cpp's keyframe {u, v, metres above the ground, yaw°, pitch°}.
  std::string keyframe() const;

 private:
  void follow_ground();
  const MeshSet& meshes_;
  Camera camera_;
  double extent_x_, extent_y_, extent_, speed_;
};

}  // namespace terrain::render
