#include "render/camera.hpp"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace terrain::render {

glm::dvec3 Camera::forward() const {
  return {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
}

glm::dmat4 Camera::relative_view_projection() const {
  const glm::dvec3 f = forward();
  // Looking straight up or down the world's z is not a heading: take up as the heading's y.
  const glm::dvec3 up =
      std::abs(f.z) > 0.999999 ? glm::dvec3(-std::sin(yaw), std::cos(yaw), 0) : glm::dvec3(0, 0, 1);
  const glm::dmat4 view = glm::lookAt(glm::dvec3(0.0), f, up);
  const glm::dmat4 projection =
      glm::perspective(fov_y, double(width) / double(height), near_plane, far_plane);
  return projection * view;
}

double Camera::focal_pixels() const {
  return height / (2.0 * std::tan(fov_y / 2));
}

double Camera::max_view_tangent() const {
  const double ty = std::tan(fov_y / 2), tx = ty * double(width) / double(height);
  return std::sqrt(tx * tx + ty * ty);
}

PixelProjection::PixelProjection(const Camera& camera)
    : view_projection(camera.relative_view_projection()),
      forward(camera.forward()),
      width(camera.width),
      height(camera.height),
      near_plane(camera.near_plane) {
  // Gribb & Hartmann: the planes are sums and differences of the matrix's rows.
  const glm::dmat4 m = glm::transpose(view_projection);  // m[i] is row i
  planes = {m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] + m[2], m[3] - m[2]};
}

bool PixelProjection::project(const glm::dvec3& relative, glm::dvec2& pixel) const {
  if (depth(relative) < near_plane) return false;
  const glm::dvec4 clip = view_projection * glm::dvec4(relative, 1.0);
  pixel = {(clip.x / clip.w + 1) * 0.5 * width, (clip.y / clip.w + 1) * 0.5 * height};
  return true;
}

bool PixelProjection::box_visible(const glm::dvec3& lo, const glm::dvec3& hi) const {
  for (const glm::dvec4& p : planes) {
    // The box corner farthest along the plane's normal.
    const glm::dvec3 v{p.x >= 0 ? hi.x : lo.x, p.y >= 0 ? hi.y : lo.y, p.z >= 0 ? hi.z : lo.z};
    if (glm::dot(glm::dvec3(p), v) + p.w < 0) return false;
  }
  return true;
}

}  // namespace terrain::render
