// What the compute-shader twins of fragment passes share: keeping the image units they bind,
// and deciding by measurement which of the two twins a GPU runs faster.
#pragma once

#include <glad/gl.h>

#include <functional>

namespace tonemap::gpu {

// Image units 0..2 as the caller had them, put back at the end of the scope: compute passes
// bind images there, and the pipeline may run inside someone else's context.
class ImageUnitsKept {
 public:
  explicit ImageUnitsKept(const GladGLContext& gl);
  ~ImageUnitsKept();
  ImageUnitsKept(const ImageUnitsKept&) = delete;
  ImageUnitsKept& operator=(const ImageUnitsKept&) = delete;

 private:
  struct Binding {
    GLint name = 0, level = 0, layered = 0, layer = 0, access = GL_READ_ONLY, format = GL_R32F;
  };
  const GladGLContext& gl_;
  Binding saved_[3];
};

// Times `fragment` and `compute` by the wall clock, each bounded by glFinish (three rounds
// each, interleaved; the first also compiles; the best of the rest counts) and says whether
// `compute` was faster.
bool compute_is_faster(const GladGLContext& gl, const std::function<void()>& fragment,
                       const std::function<void()>& compute);

}  // namespace tonemap::gpu
