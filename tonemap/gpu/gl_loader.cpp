#include "gpu/gl_loader.hpp"

#include <cstring>
#include <string>

namespace tonemap::gpu {

bool load_gl(GladGLContext& gl, ProcLoader loader) {
  auto get_string = reinterpret_cast<const GLubyte* (*)(GLenum)>(loader("glGetString"));
  const char* version =
      get_string ? reinterpret_cast<const char*>(get_string(GL_VERSION)) : nullptr;
  if (!version) throw GpuError("no current GL context (glGetString(GL_VERSION) gave nothing)");
  const bool gles = std::strncmp(version, "OpenGL ES", 9) == 0;
  const int loaded = gles ? gladLoadGLES2Context(&gl, loader) : gladLoadGLContext(&gl, loader);
  const int major = GLAD_VERSION_MAJOR(loaded), minor = GLAD_VERSION_MINOR(loaded);
  const bool new_enough = gles ? major >= 3 : (major > 3 || (major == 3 && minor >= 3));
  if (!loaded || !new_enough) {
    gl = GladGLContext{};
    throw GpuError(std::string("the context is ") + version +
                   "; the pipeline needs OpenGL 3.3 or OpenGL ES 3.0");
  }
  if (gles && !gl.EXT_color_buffer_float) {
    gl = GladGLContext{};
    throw GpuError("OpenGL ES context without GL_EXT_color_buffer_float: no float render targets");
  }
  return gles;
}

}  // namespace tonemap::gpu
