#include "render/flight.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/constants.hpp>

#include "render/camera_path.hpp"

namespace terrain::render {

namespace {
constexpr double kMaxPitch = glm::radians(89.0);  // looking straight down has no heading
constexpr double kMinSpeed = 1e-5, kMaxSpeed = 10.0;
}  // namespace

Flight::Flight(const MeshSet& meshes, const Camera& start, double speed)
    : meshes_(meshes),
      camera_(start),
      extent_x_(meshes.tiles_x() * kTileCells * meshes.spacing_x()),
      extent_y_(meshes.tiles_y() * kTileCells * meshes.spacing_y()),
      extent_(std::max(extent_x_, extent_y_)),
      speed_(std::clamp(speed, kMinSpeed, kMaxSpeed)) {
  camera_.pitch = std::clamp(camera_.pitch, -kMaxPitch, kMaxPitch);
  follow_ground();
}

void Flight::resize(int width, int height) {
  camera_.width = std::max(width, 1);
  camera_.height = std::max(height, 1);
}

void Flight::step(const FlightInput& in, double dt) {
  speed_ = std::clamp(speed_ * std::exp2(in.speed_steps), kMinSpeed, kMaxSpeed);
  const double per_pixel = camera_.fov_y / camera_.height;
  camera_.yaw += kTurnRate * dt * in.turn_left - per_pixel * in.drag_x;
  camera_.yaw = std::remainder(camera_.yaw, glm::two_pi<double>());
  camera_.pitch = std::clamp(camera_.pitch + kTurnRate * dt * in.look_up - per_pixel * in.drag_y,
                             -kMaxPitch, kMaxPitch);
  const glm::dvec3 right(std::sin(camera_.yaw), -std::cos(camera_.yaw), 0.0);
  const glm::dvec3 move =
      double(in.forward) * camera_.forward() + double(in.right) * right + glm::dvec3(0, 0, in.up);
  if (glm::length(move) > 0) {
    camera_.position += glm::normalize(move) * (speed_ * extent_ * dt);
  }
  follow_ground();
}

// Above the ground by kClearance at least; the near plane a quarter of the height above it, as
// on the paths, so that depth precision follows the camera down.
void Flight::follow_ground() {
  const double ground = ground_height(meshes_, camera_.position.x, camera_.position.y);
  camera_.position.z = std::max(camera_.position.z, ground + kClearance);
  camera_.near_plane = std::clamp(0.25 * (camera_.position.z - ground), 0.5, 100.0);
}

std::string Flight::keyframe() const {
  const glm::dvec3 p = camera_.position;
  char line[200];
  std::snprintf(line, sizeof line, "{%.5f, %.5f, %.2f, %.2f, %.2f}", p.x / extent_x_,
                -p.y / extent_y_, p.z - ground_height(meshes_, p.x, p.y), glm::degrees(camera_.yaw),
                glm::degrees(camera_.pitch));
  return line;
}

}  // namespace terrain::render
