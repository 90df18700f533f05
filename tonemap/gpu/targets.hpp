// Render targets: a texture with its framebuffer. What every stage allocates its buffers
// with, through the pipeline's own glad context.
#pragma once

#include <glad/gl.h>

namespace tonemap::gpu {

struct Target {
  GLuint texture = 0;
  GLuint framebuffer = 0;
  int width = 0;
  int height = 0;
};

// A texture read with texelFetch only (nearest filtering), contents undefined. Immutable
// storage where there is (GL 4.2, ES 3.0): ES binds only such textures as images.
GLuint make_texture(const GladGLContext& gl, int width, int height, GLenum internal_format,
                    GLenum format, GLenum type);

// A texture of `internal_format` attached to a new framebuffer; throws GpuError (and frees
// both) when the framebuffer is incomplete.
Target make_target(const GladGLContext& gl, int width, int height, GLenum internal_format,
                   GLenum format, GLenum type);
Target make_float_target(const GladGLContext& gl, int width, int height);  // RGBA32F

// Attaches `texture` to `target`'s framebuffer at GL_COLOR_ATTACHMENT0 + `index` and draws
// into attachments 0..index; throws GpuError naming `what` when that is incomplete.
void attach_color(const GladGLContext& gl, const Target& target, int index, GLuint texture,
                  const char* what);

// Makes `target` a width x height RGBA float target of `internal_format` where it is not one
// already (none yet, another size or precision); `made_format` holds the format it has.
void fit_float_target(const GladGLContext& gl, Target& target, GLenum& made_format, int width,
                      int height, GLenum internal_format);

// Frees the framebuffer and its texture (textures attached beyond 0 are their owner's).
void release(const GladGLContext& gl, Target& target);

// Binds `buffer` as the pixel-pack buffer, made first (of `bytes`, for reading back a frame's
// results behind a fence) where it is 0.
void bind_pack_buffer(const GladGLContext& gl, GLuint& buffer, GLsizeiptr bytes);

// Throws GpuError naming `what` unless the bound framebuffer is complete.
void check_complete(const GladGLContext& gl, const char* what);

}  // namespace tonemap::gpu
