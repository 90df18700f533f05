// Clears and blits obey the first viewport's scissor only: this turns that one off for our
// clears and blits and back, leaving the program's other viewports' scissor state alone.
#pragma once

#include <glad/gl.h>

namespace hdrshim {

class ScissorOff {
 public:
  explicit ScissorOff(const GladGLContext& gl);
  ~ScissorOff();
  ScissorOff(const ScissorOff&) = delete;
  ScissorOff& operator=(const ScissorOff&) = delete;

 private:
  const GladGLContext& gl_;
  bool indexed_;
  GLboolean was_;
};

}  // namespace hdrshim
