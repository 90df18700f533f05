// OpenGL's fixed-function lighting equation (GL 2.1 §2.14.1) on the CPU, in double precision,
// for lit_sphere's scene (programs/lit_sphere.h): the oracle its captures are held to.
#pragma once

#include <string>

#include "tonemap/raster.hpp"

namespace shim_test {

// What GL_LIGHTING computes at every pixel of lit_sphere's window, unclamped (the sphere's
// vertex there; 0 outside the disc), rows top-down as captures are.
tonemap::Image lit_sphere_radiance();

// Checks a run of lit_sphere: `got` (a capture's input, or what it read back of its window)
// equals the unclamped lighting to the rounding of `storage_bits` of mantissa (10: fp16).
void expect_unclamped_lighting(const tonemap::Image& got, int storage_bits,
                               const std::string& what);
// Checks what a real 8-bit window holds: the lighting clamped at 1, to the 8-bit step.
void expect_clamped_lighting(const tonemap::Image& got);

}  // namespace shim_test
