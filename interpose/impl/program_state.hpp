// The program's GL state as the program believes it to be, where that differs from the real
// state while its framebuffer 0 is ours: what it has bound, its window's draw and read
// buffers, its colour clamping, what its attribute stack saved of them, and its errors that
// our calls drained. The GL hooks answer from it and keep it up to date.
#pragma once

#include <glad/gl.h>

#include <unordered_set>
#include <vector>

namespace hdrshim {

struct ProgramState {
  // What the program believes is bound (0: its window, which is ours).
  GLuint logical_draw = 0, logical_read = 0;
  // The program's framebuffer names a bind has been seen to take: binding them again needs
  // no query of what is bound (glBindFramebuffer is on hot paths). Deleting forgets them.
  std::unordered_set<GLuint> known_framebuffers;
  // Its window's draw and read buffers, in the window's names.
  GLenum draw_buffer = GL_BACK, read_buffer = GL_BACK;
  std::vector<GLenum> pending_errors;  // the program's, drained before our calls

  // Compatibility contexts: the program's colour clamping, which holds while it draws into
  // its own framebuffers; while it draws into ours (its window) clamping is off (`clamp_off`),
  // so over-bright fixed-function lighting reaches the float buffer.
  bool clamp_off = false;
  GLint clamp_vertex = GL_TRUE, clamp_fragment = GL_FIXED_ONLY;

  struct PushedBuffers {  // glPushAttrib: the program's names of its buffers and clamping
    GLbitfield mask;
    GLenum draw_buffer, read_buffer;
    GLint clamp_vertex, clamp_fragment;
    GLint depth;  // GL_ATTRIB_STACK_DEPTH with this entry on the stack
  };
  std::vector<PushedBuffers> attrib_stack;
};

}  // namespace hdrshim
