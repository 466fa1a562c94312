#pragma once
// SemiDenseMap: the local 3D map the tracker aligns onto an event image.
// Points live in the WORLD frame; each also keeps the inverse depth (1/m) and
// its variance as estimated in the map's reference frame (T_world_ref, t_ns).
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/status.h"

namespace evtrack {

struct MapPoint {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  double inv_depth = 0.0;      // in the reference frame, 1/m
  double inv_depth_var = 0.0;  // variance of inv_depth, 1/m^2
};

struct SemiDenseMap {
  std::vector<MapPoint> points;
  SE3 T_world_ref;   // frame the map was built in (rectified left camera)
  int64_t t_ns = 0;  // time of that frame

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

// ASCII PLY (x y z in world frame), for viewing in MeshLab/CloudCompare.
Status WritePly(const SemiDenseMap& map, const std::string& path);

}  // namespace evtrack
