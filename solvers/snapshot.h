#pragma once
// Snapshot export: the map reprojected onto the negative TS and the negative
// EM at one frame (PNG, 8-bit BGR: the negative image in grey; sparsely, at
// most one map point per kOverlayCell x kOverlayCell pixels (the first in map
// order), a kOverlayDot-pixel square dot coloured by its inverse depth from blue (far) to red
// (near) over the map's range, so the image under the map stays readable),
// and the map as PLY (world frame, core/map.h).
#include <string>

#include "core/status.h"
#include "solvers/pipeline.h"

namespace evtrack {

inline constexpr int kOverlayCell = 6;  // px
inline constexpr int kOverlayDot = 2;   // px, at the point's pixel and right/below

// Writes <prefix>_ts.png, <prefix>_em.png (if an EM is given) and
// <prefix>_map.ply. Returns the first failure, naming the file.
Status WriteSnapshot(const SnapshotData& snapshot, const std::string& prefix);

// The overlay image alone (row-major BGR, width*height*3 bytes).
std::vector<uint8_t> RenderMapOverlay(const TrackingImage& image, const PinholeCamera& cam,
                                      const SemiDenseMap& map, const SE3& T_world_cam);

}  // namespace evtrack
