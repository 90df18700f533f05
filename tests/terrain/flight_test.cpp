// Interactive flight's camera (terrain/render/flight.hpp) driven by made-up input: the motions
// against directions derived from the heading here, the speed's units, the ground.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "render/camera_path.hpp"
#include "render/flight.hpp"
#include "terrain/build.hpp"
#include "terrain/dem.hpp"

using namespace terrain::render;

namespace {

const MeshSet& meshes() {
  static const terrain::Dataset d = [] {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("hdrterrain-test-" + std::to_string(::getpid())) / "flight";
    std::filesystem::create_directories(dir);
    terrain::BuildOptions o;
    o.textures = false;
    const std::string path = (dir / "fbm513.hdrt").string();
    terrain::build_dataset(*terrain::generate_fbm(513, 4), o, path);
    return terrain::Dataset::open(path);
  }();
  static const MeshSet m(d, Hierarchy::nested);
  return m;
}

Camera start() {
  return camera_on_path(PathKind::flyover, meshes(), 0, 320, 240);
}

// 2 × 2 tiles of 256 cells at the generator's spacing.
double extent() {
  return 512 * std::max(meshes().spacing_x(), meshes().spacing_y());
}

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

}  // namespace

TEST(Flight, ForwardAlongTheViewAtTheSpeedInExtents) {
  Flight f(meshes(), start(), 0.1);
  EXPECT_DOUBLE_EQ(f.extent(), extent());
  const Camera c0 = f.camera();
  FlightInput in;
  in.forward = 1;
  for (int i = 0; i < 4; ++i) f.step(in, 0.25);  // one second
  const glm::dvec3 view(std::cos(c0.pitch) * std::cos(c0.yaw),
                        std::cos(c0.pitch) * std::sin(c0.yaw), std::sin(c0.pitch));
  expect_near(f.camera().position - c0.position, 0.1 * extent() * view, 1e-6 * extent());
  in.forward = -1;
  f.step(in, 1.0);
  expect_near(f.camera().position, c0.position, 1e-6 * extent());
}

TEST(Flight, SidewaysLevelToTheRightAndUpAlongZ) {
  Flight f(meshes(), start());
  const Camera c0 = f.camera();
  FlightInput in;
  in.right = 1;
  f.step(in, 2.0);
  const glm::dvec3 level_view(std::cos(c0.yaw), std::sin(c0.yaw), 0);
  const glm::dvec3 right = glm::cross(level_view, glm::dvec3(0, 0, 1));
  const double d = Flight::kDefaultSpeed * extent() * 2.0;
  expect_near(f.camera().position - c0.position, d * right, 1e-6 * extent());
  in = {};
  in.up = 1;
  const glm::dvec3 p1 = f.camera().position;
  f.step(in, 2.0);
  expect_near(f.camera().position - p1, glm::dvec3(0, 0, d), 1e-6 * extent());
  EXPECT_EQ(f.camera().yaw, c0.yaw);
  EXPECT_EQ(f.camera().pitch, c0.pitch);
}

// Diagonal keys move at the speed, not √2 of it.
TEST(Flight, TwoKeysTogetherAtTheSameSpeed) {
  Flight f(meshes(), start());
  const glm::dvec3 p0 = f.camera().position;
  FlightInput in;
  in.forward = 1, in.right = 1, in.up = 1;
  f.step(in, 1.0);
  EXPECT_NEAR(glm::length(f.camera().position - p0), Flight::kDefaultSpeed * extent(),
              1e-9 * extent());
}

// A drag across the window's height turns by the field of view; keys at the turn rate.
TEST(Flight, DragAndKeysLook) {
  Flight f(meshes(), start());
  const Camera c0 = f.camera();
  FlightInput in;
  in.drag_x = 240, in.drag_y = 24;  // right, down
  f.step(in, 0.5);
  EXPECT_NEAR(std::remainder(f.camera().yaw - (c0.yaw - c0.fov_y), 2 * M_PI), 0, 1e-12);
  EXPECT_NEAR(f.camera().pitch, c0.pitch - 0.1 * c0.fov_y, 1e-12);
  EXPECT_EQ(f.camera().position, c0.position);  // a drag alone does not move
  in = {};
  in.turn_left = 1, in.look_up = -1;
  const Camera c1 = f.camera();
  f.step(in, 0.5);
  EXPECT_NEAR(std::remainder(f.camera().yaw - c1.yaw - 0.5 * Flight::kTurnRate, 2 * M_PI), 0,
              1e-12);
  EXPECT_NEAR(f.camera().pitch, c1.pitch - 0.5 * Flight::kTurnRate, 1e-12);
  in = {};
  in.look_up = -1;
  f.step(in, 10.0);  // straight down has no heading: the pitch stops short of it
  EXPECT_NEAR(f.camera().pitch, -89.0 * M_PI / 180, 1e-12);
}

TEST(Flight, SpeedDoublesAndHalves) {
  Flight f(meshes(), start());
  FlightInput in;
  in.speed_steps = 3;
  f.step(in, 0);
  EXPECT_DOUBLE_EQ(f.speed(), 8 * Flight::kDefaultSpeed);
  in.speed_steps = -5;
  f.step(in, 0);
  EXPECT_DOUBLE_EQ(f.speed(), Flight::kDefaultSpeed / 4);
  in.speed_steps = 100;
  f.step(in, 0);
  EXPECT_DOUBLE_EQ(f.speed(), 10.0);  // the largest
}

// Flying down stops at the clearance above the ground, the near plane following.
TEST(Flight, StaysAboveTheGround) {
  Flight f(meshes(), start());
  FlightInput in;
  in.up = -1;
  for (int i = 0; i < 100; ++i) f.step(in, 1.0);
  const Camera& c = f.camera();
  EXPECT_NEAR(c.position.z, ground_height(meshes(), c.position.x, c.position.y) + 2.0, 1e-9);
  EXPECT_EQ(c.near_plane, 0.5);
}

// The keyframe is camera_path.cpp's: fractions of the extent east and south, metres above the
// ground, degrees.
TEST(Flight, KeyframeInThePathsCoordinates) {
  const Flight f(meshes(), start());
  const Camera& c = f.camera();
  double u, v, agl, yaw, pitch;
  ASSERT_EQ(
      std::sscanf(f.keyframe().c_str(), "{%lf, %lf, %lf, %lf, %lf}", &u, &v, &agl, &yaw, &pitch), 5)
      << f.keyframe();
  EXPECT_NEAR(u * 512 * meshes().spacing_x(), c.position.x, 1e-5 * extent());
  EXPECT_NEAR(-v * 512 * meshes().spacing_y(), c.position.y, 1e-5 * extent());
  EXPECT_NEAR(agl, c.position.z - ground_height(meshes(), c.position.x, c.position.y), 0.01);
  EXPECT_NEAR(yaw, c.yaw * 180 / M_PI, 0.01);
  EXPECT_NEAR(pitch, -20, 0.01);  // the flyover's
}
