// Loads a glad context instance for the current GL context, checking what the pipeline needs.
#pragma once

#include <glad/gl.h>

#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

// Fills `gl` from `loader` for the current context and returns whether it is OpenGL ES.
// Throws GpuError (and leaves `gl` empty) without a current context, below OpenGL 3.3 /
// OpenGL ES 3.0, or for ES without GL_EXT_color_buffer_float (no float render targets).
bool load_gl(GladGLContext& gl, ProcLoader loader);

}  // namespace tonemap::gpu
