// The GL half of the memory manager, kept thin: one buffer object of the pool's size holding
// every resident tile's vertices and indices at the offsets the pager chose, and the frame's
// plan applied to it in order (glBufferSubData for writes, glCopyBufferSubData for tiles moved
// to a larger chunk). GL 3.3 core or GLES 3.0, entry points from the caller's glad context.
#pragma once

#include <cstdint>
#include <span>

#include "terrain/pager.hpp"

struct GladGLContext;

namespace terrain {

class GlTilePool {
 public:
  // Allocates the buffer (uninitialised, GL_DYNAMIC_DRAW) in the current context; throws
  // std::runtime_error when GL cannot (GL_OUT_OF_MEMORY).
  GlTilePool(const GladGLContext& gl, uint64_t pool_bytes);
  ~GlTilePool();  // deletes the buffer: the same context must be current
  GlTilePool(const GlTilePool&) = delete;
  GlTilePool& operator=(const GlTilePool&) = delete;

  // The buffer: bind it as GL_ARRAY_BUFFER (attribute pointers at TileDraw::chunk_offset) and
  // GL_ELEMENT_ARRAY_BUFFER (indices at TileDraw::index_offset) in the terrain's VAO.
  unsigned buffer() const { return buffer_; }
  uint64_t bytes() const { return bytes_; }
  // Applies the ops in order; leaves GL_COPY_READ/WRITE_BUFFER bound to 0 and the array
  // buffer binding as it found it. Returns the bytes written.
  uint64_t apply(std::span<const PoolOp> ops);

 private:
  const GladGLContext& gl_;
  unsigned buffer_ = 0;
  uint64_t bytes_ = 0;
};

}  // namespace terrain
