// One frame through the whole reference: luminance, log-average, (adapted) key, operator,
// colour recovery.
#pragma once

#include <functional>

#include "tonemap/params.hpp"
#include "tonemap/reference.hpp"

namespace tonemap {

struct FrameResult {
  ImageD image;                     // linear display RGB(A); 8-bit encoding is encode.hpp's job
  double log_average = 0;           // this frame's Eq. 1
  double key_luminance = 0;         // the L̄w used in Eq. 2 (the adapted one in a sequence)
  double white = 0;                 // resolved white point (+inf: none)
  SanitizeCounts sanitized;         // input samples the sanitiser replaced
  std::vector<size_t> zone_counts;  // local operator only
  int zones_run = 0;                // local: scales computed (zones = auto: as many as needed)
  size_t settled_pixels = 0;        // zones = auto: pixels no scale could change (global)
};

// Maps the frame's own log-average to the L̄w used in Eq. 2: in a sequence, the adaptation
// state fed with it. Its result must be finite and positive.
using KeyLuminance = std::function<double(double frame_log_average)>;

// Tone-maps one frame; without `key_luminance` the frame is mapped on its own.
FrameResult tone_map(const Image& image, const ToneMapParams& params,
                     const KeyLuminance& key_luminance = {});

// The global operator (params.zones = 0) of tone_map without its planes of doubles: a first
// pass over the image for the log-average (and the largest luminance, for white = max), then
// each row on its own with the same arithmetic, so that the rows handed to `row` (y, then
// width * channels samples) are tone_map's result exactly. `row` may overwrite row y of
// `image`: no row is read after it was handed. The result has every field but `image`.
using RowSink = std::function<void(int y, const double* samples)>;
FrameResult tone_map_global_rows(const Image& image, const ToneMapParams& params,
                                 const KeyLuminance& key_luminance, const RowSink& row);

}  // namespace tonemap
