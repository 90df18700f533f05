// The camera paths of terrain-anchors.md §9 (P1–P4): keyframes in coordinates relative to the
// data set (fractions of its extent, heights in tile widths or metres above the ground),
// interpolated by Catmull–Rom splines and evaluated at simulated time (a fixed dt of 1/60 s per
// frame, never the wall clock), so that a run is the same on every machine.
#pragma once

#include <optional>
#include <string>

#include "render/camera.hpp"
#include "render/mesh_set.hpp"

namespace terrain::render {

// sunward: the shim's demo flight (not one of P1–P4), on the data set's line through its centre
// along the sun's azimuth: over the highest ridge on the sun's side, the sun behind, down into
// the lowest ground on the other side while turning to face the sun (the slopes seen face away
// from it), then climbing and looking up into the sun.
enum class PathKind { flyover, grazing, zoom, yaw, sunward };

std::optional<PathKind> path_named(const std::string& name);
const char* path_name(PathKind kind);

inline constexpr double kFrameSeconds = 1.0 / 60.0;
inline constexpr double kPathSeconds = 10.0;  // 600 frames; later frames loop

// The camera of path `kind` at `seconds`, fitted to the data set's extent; the sunward path
// also to the sun's azimuth (degrees clockwise from north).
Camera camera_on_path(PathKind kind, const MeshSet& meshes, double seconds, int width, int height,
                      double sun_azimuth_deg = 315);

// The full-resolution surface's height in metres at world (x, y), clamped to the data set.
double ground_height(const MeshSet& meshes, double x, double y);

}  // namespace terrain::render
