// The camera: a position in world metres (double), a heading and a pitch, a perspective
// projection (GLM). World frame: x east, y north, z up; a data set's sample (gx, gy) (gy counting
// rows southwards) lies at (gx · spacing_x, −gy · spacing_y). Everything the GPU sees is relative
// to the camera, so float precision does not depend on how far from the origin the camera is.
#pragma once

#include <array>
#include <glm/glm.hpp>

namespace terrain::render {

struct Camera {
  glm::dvec3 position{0.0};
  double yaw = 0;    // radians, 0 looking east, counter-clockwise seen from above
  double pitch = 0;  // radians, positive looking up
  double fov_y = glm::radians(50.0);
  int width = 1024, height = 768;
  double near_plane = 1.0, far_plane = 2e5;

  glm::dvec3 forward() const;
  // World → camera-relative clip space, the camera at the origin (the view has no translation).
  glm::dmat4 relative_view_projection() const;
  // Pixels per unit of x/z and y/z (square pixels): height / (2 tan(fov_y / 2)).
  double focal_pixels() const;
  // The largest |(x, y)| / depth of a point inside the view: the tangent of the frustum's
  // half-diagonal.
  double max_view_tangent() const;
};

// Clip-space → pixel coordinates (origin at the lower left), and the camera-relative frustum.
struct PixelProjection {
  explicit PixelProjection(const Camera& camera);
  // False where the point is behind the near plane; pixel otherwise (it may be off screen).
  bool project(const glm::dvec3& relative, glm::dvec2& pixel) const;
  bool on_screen(const glm::dvec2& pixel) const {
    return pixel.x >= 0 && pixel.y >= 0 && pixel.x <= width && pixel.y <= height;
  }
  // Whether an axis-aligned box (camera-relative) lies at least partly inside the frustum.
  bool box_visible(const glm::dvec3& lo, const glm::dvec3& hi) const;
  double depth(const glm::dvec3& relative) const { return glm::dot(forward, relative); }

  glm::dmat4 view_projection;
  glm::dvec3 forward;
  std::array<glm::dvec4, 6> planes;  // inside: dot(plane, (p, 1)) >= 0
  double width, height, near_plane;
};

}  // namespace terrain::render
