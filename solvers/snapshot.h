#pragma once
// Snapshot export: the map reprojected onto the negative TS and the negative
// EM at one frame (PNG, 8-bit BGR: the negative image in grey, each map
// point that projects inside the image a red pixel), and the map as PLY
// (world frame, core/map.h).
#include <string>

#include "core/status.h"
#include "solvers/pipeline.h"

namespace evtrack {

// Writes <prefix>_ts.png, <prefix>_em.png (if an EM is given) and
// <prefix>_map.ply. Returns the first failure, naming the file.
Status WriteSnapshot(const SnapshotData& snapshot, const std::string& prefix);

// The overlay image alone (row-major BGR, width*height*3 bytes).
std::vector<uint8_t> RenderMapOverlay(const TrackingImage& image, const PinholeCamera& cam,
                                      const SemiDenseMap& map, const SE3& T_world_cam);

}  // namespace evtrack
