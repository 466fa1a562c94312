#pragma once
// Scenes of textured rectangles ("quads") in the world frame, intersected
// analytically by camera rays (exact depth, no mesh).
//
// World frame of the catalogue scenes: the camera starts at the origin looking
// along +z (x right, y down); the main wall is the plane z = wall_z facing the
// camera. A quad is origin + s*axis_u + t*axis_v, s in [0, size_u], t in
// [0, size_v] (metres); its texture maps (s, t) to texels
// (tex_u0 + s * texels_per_m, tex_v0 + t * texels_per_m).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "core/sim/texture.h"
#include "core/status.h"

namespace evtrack {
namespace sim {

struct Quad {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();  // unit
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();  // unit, orthogonal to axis_u
  double size_u = 1, size_v = 1;
  int texture = 0;
  double texels_per_m = 200;
  double tex_u0 = 0, tex_v0 = 0;
  Eigen::Vector3d normal() const { return axis_u.cross(axis_v).normalized(); }
};

struct Scene {
  std::string kind;
  std::vector<std::shared_ptr<const MipTexture>> textures;
  std::vector<Quad> quads;
  float background = 0.5f;  // intensity where no quad is hit (depth 0)
  double wall_z = 2.0;      // the main wall (for trajectories and checks)

  // Adds the 5 visible faces (all but the back, z = max) of an axis-aligned box.
  void AddBox(const Eigen::Vector3d& min_corner, const Eigen::Vector3d& max_corner, int texture,
              double texels_per_m, double tex_u0, double tex_v0);
  // Nearest hit along origin + s * dir (s > 0); false if none.
  bool Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double* s, int* quad) const;
};

enum class SceneKind { kOffice, kPoster, kCheckerboard, kBoxes };
bool ParseSceneKind(const std::string& name, SceneKind* kind);
const char* SceneKindName(SceneKind kind);

// The catalogue scenes: one textured wall (office/poster/checkerboard) at
// 2.0 m, 12 m x 10 m, 200 texels/m; boxes: a poster wall at 3.0 m with four
// office-textured boxes 1.4-2.4 m from the start position.
Scene MakeScene(SceneKind kind, uint64_t seed);

}  // namespace sim
}  // namespace evtrack
