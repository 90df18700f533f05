#include "compute_pass.hpp"

#include <algorithm>

#include "gpu/stage_timer.hpp"

namespace tonemap::gpu {

ImageUnitsKept::ImageUnitsKept(const GladGLContext& gl) : gl_(gl) {
  for (GLuint u = 0; u < 3; ++u) {
    gl_.GetIntegeri_v(GL_IMAGE_BINDING_NAME, u, &saved_[u].name);
    gl_.GetIntegeri_v(GL_IMAGE_BINDING_LEVEL, u, &saved_[u].level);
    gl_.GetIntegeri_v(GL_IMAGE_BINDING_LAYERED, u, &saved_[u].layered);
    gl_.GetIntegeri_v(GL_IMAGE_BINDING_LAYER, u, &saved_[u].layer);
    gl_.GetIntegeri_v(GL_IMAGE_BINDING_ACCESS, u, &saved_[u].access);
    gl_.GetIntegeri_v(GL_IMAGE_BINDING_FORMAT, u, &saved_[u].format);
  }
}

ImageUnitsKept::~ImageUnitsKept() {
  for (GLuint u = 0; u < 3; ++u) {
    const Binding& b = saved_[u];
    gl_.BindImageTexture(u, static_cast<GLuint>(b.name), b.level, static_cast<GLboolean>(b.layered),
                         b.layer, static_cast<GLenum>(b.access), static_cast<GLenum>(b.format));
  }
}

bool compute_is_faster(const GladGLContext& gl, const std::function<void()>& fragment,
                       const std::function<void()>& compute) {
  double best[2] = {1e300, 1e300};
  for (int round = 0; round < 3; ++round) {
    for (int path = 0; path < 2; ++path) {
      const double ms = finished_ms(gl, path == 1 ? compute : fragment);
      if (round > 0) best[path] = std::min(best[path], ms);
    }
  }
  return best[1] < best[0];
}

}  // namespace tonemap::gpu
