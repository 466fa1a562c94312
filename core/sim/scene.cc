#include "core/sim/scene.h"

#include <limits>

namespace evtrack {
namespace sim {

bool ParseSceneKind(const std::string& name, SceneKind* kind) {
  if (name == "office")
    *kind = SceneKind::kOffice;
  else if (name == "poster")
    *kind = SceneKind::kPoster;
  else if (name == "checkerboard")
    *kind = SceneKind::kCheckerboard;
  else if (name == "boxes")
    *kind = SceneKind::kBoxes;
  else
    return false;
  return true;
}

const char* SceneKindName(SceneKind kind) {
  switch (kind) {
    case SceneKind::kOffice:
      return "office";
    case SceneKind::kPoster:
      return "poster";
    case SceneKind::kCheckerboard:
      return "checkerboard";
    case SceneKind::kBoxes:
      return "boxes";
  }
  return "?";
}

void Scene::AddBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int texture, double tpm, double u0,
                   double v0) {
  const Eigen::Vector3d d = b - a;
  auto add = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double su,
                 double sv, double du) {
    Quad q;
    q.origin = o;
    q.axis_u = u;
    q.axis_v = v;
    q.size_u = su;
    q.size_v = sv;
    q.texture = texture;
    q.texels_per_m = tpm;
    q.tex_u0 = u0 + du * tpm;
    q.tex_v0 = v0;
    quads.push_back(q);
  };
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  add(a, X, Y, d.x(), d.y(), 0);                                                 // front (z = min)
  add(a, Z, Y, d.z(), d.y(), d.x());                                             // left side (x = min)
  add(Eigen::Vector3d(b.x(), a.y(), a.z()), Z, Y, d.z(), d.y(), d.x() + d.z());  // right side
  add(a, X, Z, d.x(), d.z(), d.x() + 2 * d.z());                                 // top (y = min)
  add(Eigen::Vector3d(a.x(), b.y(), a.z()), X, Z, d.x(), d.z(), 2 * d.x() + 2 * d.z());  // bottom
}

bool Scene::Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double* s_out,
                      int* quad_out) const {
  double best = std::numeric_limits<double>::infinity();
  int best_q = -1;
  for (size_t i = 0; i < quads.size(); ++i) {
    const Quad& q = quads[i];
    const Eigen::Vector3d n = q.normal();
    const double den = n.dot(dir);
    if (std::abs(den) < 1e-12) continue;
    const double s = n.dot(q.origin - o) / den;
    if (!(s > 1e-9) || s >= best) continue;
    const Eigen::Vector3d p = o + s * dir - q.origin;
    const double u = p.dot(q.axis_u), v = p.dot(q.axis_v);
    if (u < 0 || v < 0 || u > q.size_u || v > q.size_v) continue;
    best = s;
    best_q = static_cast<int>(i);
  }
  if (best_q < 0) return false;
  *s_out = best;
  *quad_out = best_q;
  return true;
}

Scene MakeScene(SceneKind kind, uint64_t seed) {
  Scene scene;
  scene.kind = SceneKindName(kind);
  const double tpm = 200;
  const uint64_t tex_seed = MixSeed(seed, 11);
  auto wall = [&](double z, double half_w, double half_h, int tex) {
    Quad q;
    q.origin = Eigen::Vector3d(-half_w, -half_h, z);
    q.size_u = 2 * half_w;
    q.size_v = 2 * half_h;
    q.texture = tex;
    q.texels_per_m = tpm;
    scene.quads.push_back(q);
  };
  const int W = static_cast<int>(12 * tpm), H = static_cast<int>(10 * tpm);
  switch (kind) {
    case SceneKind::kOffice:
      scene.textures.push_back(std::make_shared<MipTexture>(MakeOfficeTexture(tex_seed, W, H, tpm)));
      scene.wall_z = 2.0;
      wall(scene.wall_z, 6, 5, 0);
      break;
    case SceneKind::kPoster:
      scene.textures.push_back(std::make_shared<MipTexture>(MakePosterTexture(tex_seed, W, H, tpm)));
      scene.wall_z = 2.0;
      wall(scene.wall_z, 6, 5, 0);
      break;
    case SceneKind::kCheckerboard:
      scene.textures.push_back(std::make_shared<MipTexture>(MakeCheckerTexture(tex_seed, W, H, tpm)));
      scene.wall_z = 2.0;
      wall(scene.wall_z, 6, 5, 0);
      break;
    case SceneKind::kBoxes: {
      const int Wb = static_cast<int>(14 * tpm), Hb = static_cast<int>(12 * tpm);
      scene.textures.push_back(std::make_shared<MipTexture>(MakePosterTexture(tex_seed, Wb, Hb, tpm)));
      scene.textures.push_back(
          std::make_shared<MipTexture>(MakeOfficeTexture(MixSeed(seed, 12), 8 * tpm, 3 * tpm, tpm)));
      scene.wall_z = 3.0;
      // Boxes first so that equal-depth ties go to them (none expected).
      scene.AddBox({-1.1, -0.7, 1.5}, {-0.4, 0.0, 2.0}, 1, tpm, 0, 0);
      scene.AddBox({0.3, -0.9, 1.9}, {1.1, -0.2, 2.4}, 1, tpm, 0, 0.7 * tpm);
      scene.AddBox({-0.3, 0.2, 1.7}, {0.5, 0.8, 2.1}, 1, tpm, 2.0 * tpm, 1.3 * tpm);
      scene.AddBox({0.9, 0.3, 2.3}, {1.6, 1.1, 2.6}, 1, tpm, 4.0 * tpm, 0);
      wall(scene.wall_z, 7, 6, 0);
      break;
    }
  }
  return scene;
}

}  // namespace sim
}  // namespace evtrack
