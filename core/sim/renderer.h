#pragma once
// Analytic renderer of a Scene for a distortion-free pinhole camera: each
// pixel's ray (through the pixel centre, integer coordinates) is intersected
// with every quad; the nearest hit gives the depth (z in the camera frame,
// metres) and a trilinear mip-mapped texture sample whose level follows the
// pixel footprint on the surface. No hit: scene.background, depth 0.
//
// The renderer keeps a reference to the scene (it must outlive the renderer)
// and precomputes the per-pixel ray directions once.
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/sim/scene.h"

namespace evtrack {
namespace sim {

class Renderer {
 public:
  Renderer(const Scene& scene, const PinholeCamera& camera);
  // intensity (may be null): width*height values in [0, 1]; depth_m (may be
  // null): width*height metres along the optical axis, 0 = no surface.
  void Render(const SE3& T_world_cam, float* intensity, float* depth_m) const;
  // Depth (z in the camera frame) of the surface seen through pixel (x, y),
  // 0 if none (any sub-pixel position).
  double DepthAt(const SE3& T_world_cam, double x, double y) const;
  const PinholeCamera& camera() const { return cam_; }

 private:
  const Scene& scene_;
  PinholeCamera cam_;
  std::vector<float> dir_x_, dir_y_, inv_norm_;  // ray (x, y, 1) in the camera frame, 1/|ray|
};

}  // namespace sim
}  // namespace evtrack
