// Gamma ramps the program sets for its screen (XF86VidMode, XRandR). A game that brightens
// its picture with the screen's ramp would be brightened twice under us: once by the ramp,
// once by the tone mapping, whose adaptation already chooses the exposure. So the ramp never
// reaches the screen (HDRSHIM_GAMMA_RAMP=input, the default): the program's calls set and
// read back a ramp of ours, and its picture is read through that ramp before tone mapping
// (Pipeline::set_gamma_ramp), where the adaptation evens out the brightening and keeps the
// ramp's shape. `ignore` drops the ramp; `pass` sends it to the screen, as without us.
#pragma once

#include <cstdint>

#include "tonemap/gamma_ramp.hpp"

namespace hdrshim {

// The ramp the program set last, on any screen or CRTC (a game's window is on one), and a
// number that changes whenever it does (0: never set).
std::uint64_t program_ramp_generation();
tonemap::GammaRamp program_ramp();

}  // namespace hdrshim
