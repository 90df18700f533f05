#include "terrain/gl_tile_pool.hpp"

#include <glad/gl.h>

#include <stdexcept>
#include <string>

namespace terrain {

GlTilePool::GlTilePool(const GladGLContext& gl, uint64_t pool_bytes) : gl_(gl), bytes_(pool_bytes) {
  while (gl_.GetError() != GL_NO_ERROR) {
  }
  gl_.GenBuffers(1, &buffer_);
  // GL_COPY_WRITE_BUFFER: a binding no vertex array or draw state depends on.
  gl_.BindBuffer(GL_COPY_WRITE_BUFFER, buffer_);
  gl_.BufferData(GL_COPY_WRITE_BUFFER, static_cast<GLsizeiptr>(pool_bytes), nullptr,
                 GL_DYNAMIC_DRAW);
  gl_.BindBuffer(GL_COPY_WRITE_BUFFER, 0);
  if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR) {
    gl_.DeleteBuffers(1, &buffer_);
    throw std::runtime_error("the terrain pool's buffer of " + std::to_string(pool_bytes) +
                             " bytes could not be allocated (GL error " + std::to_string(e) + ")");
  }
}

GlTilePool::~GlTilePool() {
  gl_.DeleteBuffers(1, &buffer_);
}

uint64_t GlTilePool::apply(std::span<const PoolOp> ops) {
  uint64_t written = 0;
  gl_.BindBuffer(GL_COPY_WRITE_BUFFER, buffer_);
  gl_.BindBuffer(GL_COPY_READ_BUFFER, buffer_);
  for (const PoolOp& op : ops) {
    if (op.bytes == 0) continue;
    if (op.kind == PoolOp::Write) {
      gl_.BufferSubData(GL_COPY_WRITE_BUFFER, static_cast<GLintptr>(op.dst),
                        static_cast<GLsizeiptr>(op.bytes), op.data);
      written += op.bytes;
    } else {
      gl_.CopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER,
                            static_cast<GLintptr>(op.src), static_cast<GLintptr>(op.dst),
                            static_cast<GLsizeiptr>(op.bytes));
    }
  }
  gl_.BindBuffer(GL_COPY_READ_BUFFER, 0);
  gl_.BindBuffer(GL_COPY_WRITE_BUFFER, 0);
  return written;
}

}  // namespace terrain
