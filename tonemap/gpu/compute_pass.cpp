#include "compute_pass.hpp"

#include <algorithm>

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

bool compute_is_faster(const GladGLContext& gl, bool gles, const std::function<void()>& fragment,
                       const std::function<void()>& compute) {
  const bool timers = !gles || (gl.EXT_disjoint_timer_query && gl.GetQueryObjectui64vEXT);
  if (!timers) return false;
  GLuint query = 0;
  gl.GenQueries(1, &query);
  double best[2] = {1e300, 1e300};
  for (int round = 0; round < 2; ++round) {
    for (int path = 0; path < 2; ++path) {
      gl.Finish();
      gl.BeginQuery(GL_TIME_ELAPSED, query);
      (path == 1 ? compute : fragment)();
      gl.Finish();
      gl.EndQuery(GL_TIME_ELAPSED);
      GLuint64 ns = 0;
      if (gles) {
        gl.GetQueryObjectui64vEXT(query, GL_QUERY_RESULT, &ns);
      } else {
        gl.GetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
      }
      if (round > 0) best[path] = std::min(best[path], static_cast<double>(ns));
    }
  }
  gl.DeleteQueries(1, &query);
  return best[1] < best[0];
}

}  // namespace tonemap::gpu
