#pragma once
// Point selection for a frame: the map points that project inside the image
// mask at the initial pose (core/projection.h's pi and depth test) are the
// candidates; up to max_points of them are drawn at random (partial
// Fisher-Yates with an mt19937_64 stream seeded by MixSeed(seed, 0): same
// seed, same sample), in the map's REFERENCE frame. whole_map: every map
// point is a candidate (the original samples its whole local map; points out
// of view give the blank residual and a zero Jacobian row).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/map.h"
#include "representations/tracking_image.h"

namespace evtrack {

// *T_cur_ref_init = T_world_cam_init^-1 * map.T_world_ref. Returns the number
// of candidates.
int SelectMapPoints(const SemiDenseMap& map, const SE3& T_world_cam_init, const PinholeCamera& cam,
                    const TrackingImage& image, int max_points, uint64_t seed,
                    std::vector<Eigen::Vector3d>* points_ref, SE3* T_cur_ref_init, bool whole_map = false);

}  // namespace evtrack
