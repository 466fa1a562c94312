#include "solvers/point_selection.h"

#include <algorithm>
#include <random>

#include "core/projection.h"
#include "core/random.h"

namespace evtrack {

int SelectMapPoints(const SemiDenseMap& map, const SE3& T_world_cam_init, const PinholeCamera& cam,
                    const TrackingImage& image, int max_points, uint64_t seed,
                    std::vector<Eigen::Vector3d>* points_ref, SE3* T_cur_ref_init, bool whole_map) {
  const SE3 T_ref_world = map.T_world_ref.inverse();
  *T_cur_ref_init = T_world_cam_init.inverse() * map.T_world_ref;
  const SE3 T_cur_world = T_world_cam_init.inverse();
  const Eigen::Matrix3d R = T_cur_world.rotation();
  const Eigen::Vector3d t = T_cur_world.translation();
  const size_t np = map.points.size();
  std::vector<uint32_t> candidates(np);
  size_t n = 0;
  if (whole_map) {
    for (size_t i = 0; i < np; ++i) candidates[i] = static_cast<uint32_t>(i);
    n = np;
  } else {
    // The projection pass (core/projection.h: ProjectRectified for every
    // map point, in place), then the indices of the candidates in order
    // (branch-free).
    thread_local std::vector<int32_t> pixel;
    thread_local std::vector<uint8_t> inside;
    pixel.resize(np);
    inside.resize(np);
    ProjectedPoints out;
    out.pixel = pixel.data();
    out.inside = inside.data();
    ProjectRectifiedBatch(map.points.data(), np, R, t, cam, image.width(), image.height(), out);
    const uint8_t* mask = image.valid().data();
    for (size_t i = 0; i < np; ++i) {
      candidates[n] = static_cast<uint32_t>(i);
      n += inside[i] & (mask[pixel[i]] != 0);
    }
  }
  const size_t m = std::min<size_t>(n, static_cast<size_t>(max_points));
  std::mt19937_64 rng(MixSeed(seed, 0));
  for (size_t i = 0; i < m && m < n; ++i) {
    // Uniform in [i, n): 128-bit multiply (Lemire), no modulo bias worth noting.
    const uint64_t span = n - i;
    const size_t j = i + static_cast<size_t>((static_cast<unsigned __int128>(rng()) * span) >> 64);
    std::swap(candidates[i], candidates[j]);
  }
  points_ref->resize(m);
  const Eigen::Matrix3d Rr = T_ref_world.rotation();
  const Eigen::Vector3d tr = T_ref_world.translation();
  for (size_t i = 0; i < m; ++i) (*points_ref)[i] = Rr * map.points[candidates[i]].p_world + tr;
  return static_cast<int>(n);
}

}  // namespace evtrack
