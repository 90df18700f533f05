#include "scissor_off.hpp"

namespace hdrshim {

ScissorOff::ScissorOff(const GladGLContext& gl)
    : gl_(gl), indexed_(gl.VERSION_4_1 && gl.IsEnabledi && gl.Enablei && gl.Disablei) {
  was_ = indexed_ ? gl_.IsEnabledi(GL_SCISSOR_TEST, 0) : gl_.IsEnabled(GL_SCISSOR_TEST);
  if (indexed_) {
    gl_.Disablei(GL_SCISSOR_TEST, 0);
  } else {
    gl_.Disable(GL_SCISSOR_TEST);
  }
}

ScissorOff::~ScissorOff() {
  if (!was_) return;
  if (indexed_) {
    gl_.Enablei(GL_SCISSOR_TEST, 0);
  } else {
    gl_.Enable(GL_SCISSOR_TEST);
  }
}

}  // namespace hdrshim
