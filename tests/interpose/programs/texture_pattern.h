/* The texture textured_quad uploads, shared with the tests that check its dump and its
 * replacement (texture_pack_test.cpp): 16x16, four quadrants of one colour each, in upload
 * order (row 0 first): red, green (x >= 8) in rows 0-7; blue, white in rows 8-15. As DXT1,
 * the same quadrants as solid blocks (colour0 with every index 0, colour1 black). */
#ifndef HDRSHIM_TEST_TEXTURE_PATTERN_H
#define HDRSHIM_TEXTURE_PATTERN_H

#include <stddef.h>
#include <stdint.h>

enum { kPatternSize = 16, kPatternDxt1Bytes = (kPatternSize / 4) * (kPatternSize / 4) * 8 };

/* Quadrant q (0: x < 8 and row < 8, 1: x >= 8 and row < 8, 2, 3: rows 8-15) as RGBA8. */
static inline void pattern_quadrant_rgba(int q, unsigned char rgba[4]) {
  static const unsigned char colours[4][4] = {
      {255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 255}};
  for (int k = 0; k < 4; ++k) rgba[k] = colours[q][k];
}

static inline int pattern_quadrant(int x, int row) {
  return (x >= kPatternSize / 2) + 2 * (row >= kPatternSize / 2);
}

/* The pattern's RGBA8 texels, rows without padding. */
static inline void pattern_rgba8(unsigned char out[kPatternSize * kPatternSize * 4]) {
  for (int row = 0; row < kPatternSize; ++row) {
    for (int x = 0; x < kPatternSize; ++x)
      pattern_quadrant_rgba(pattern_quadrant(x, row), &out[(row * kPatternSize + x) * 4]);
  }
}

/* The pattern as DXT1 blocks (RGB565 colours that expand exactly to 0 and 255). */
static inline void pattern_dxt1(unsigned char out[kPatternDxt1Bytes]) {
  static const uint16_t colours[4] = {0xF800, 0x07E0, 0x001F, 0xFFFF};
  const int blocks = kPatternSize / 4;
  for (int by = 0; by < blocks; ++by) {
    for (int bx = 0; bx < blocks; ++bx) {
      unsigned char* b = &out[(by * blocks + bx) * 8];
      const uint16_t c0 = colours[pattern_quadrant(bx * 4, by * 4)];
      b[0] = (unsigned char)(c0 & 0xFF);
      b[1] = (unsigned char)(c0 >> 8);
      for (int i = 2; i < 8; ++i) b[i] = 0; /* colour1 black; every index 0: colour0 */
    }
  }
}

#endif
