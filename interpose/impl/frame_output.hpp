// What a frame leaves behind when asked: the statistics line (HDRSHIM_STATS, JSON lines) and
// captures (HDRSHIM_CAPTURE_DIR: the HDR input as EXR, the output as PNG, the statistics as
// JSON). Called in the private context, after the tone map and before the frame is shown.
#pragma once

#include <nlohmann/json.hpp>

#include "context.hpp"

namespace hdrshim {

nlohmann::json frame_statistics(const ContextRecord& c, double dt, const InputDecision& input);
void write_statistics_line(const nlohmann::json& statistics);
bool capture_wanted(const ContextRecord& c);
// Reads the program's frame (our colour buffer) and what we drew into the drawable back, and writes
// them; `front` when the frame went to the front buffer.
void capture_frame(ContextRecord& c, const nlohmann::json& statistics, bool front);

}  // namespace hdrshim
