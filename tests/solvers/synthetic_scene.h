#pragma once
// Test helpers: small synthetic scenes with a known answer (header-only).
//  * a 346x260 rectified rig (the simulator's calibration, f = 200);
//  * map points on straight segments (textured scene) or on long horizontal
//    lines only (degenerate scene), in the reference frame (= world here);
//  * a negative tracking image rendered analytically from the points at a
//    known pose: Ibar = 255 (1 - max_i exp(-d_i^2 / 2 sigma^2)), d_i the pixel
//    distance to the projection of point i (sub-pixel exact);
//  * events at the projected pixels, for building real TS / EM images.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "core/camera.h"
#include "core/events.h"
#include "core/geometry.h"
#include "representations/tracking_image.h"

namespace evtrack {
namespace test_scene {

inline StereoRig Rig() { return StereoRig::Rectified(346, 260, 200.0, 173.0, 130.0, 0.15); }

// Segments in fronto-parallel planes at depths 0.8 .. 1.6 m, random
// orientations, points every ~0.5 px, all visible from the identity pose.
inline std::vector<Eigen::Vector3d> TexturedPoints(const PinholeCamera& cam, uint64_t seed,
                                                   int segments = 40) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  for (int s = 0; s < segments; ++s) {
    const double z = 0.8 + 0.8 * U(rng);
    const double cx = 30 + (cam.width - 60) * U(rng), cy = 30 + (cam.height - 60) * U(rng);
    const double th = M_PI * U(rng), len = 40 + 80 * U(rng);
    const int n = static_cast<int>(len / 0.5);
    for (int i = 0; i <= n; ++i) {
      const double a = -0.5 * len + i * 0.5;
      const double u = cx + a * std::cos(th), v = cy + a * std::sin(th);
      if (u < 2 || v < 2 || u > cam.width - 3 || v > cam.height - 3) continue;
      pts.push_back(cam.BackProject(Eigen::Vector2d(u, v), z));
    }
  }
  return pts;
}

// Horizontal lines (constant image row at the identity pose) on a plane at
// z = 1 m, spanning far beyond the image width so that no line end is seen.
inline std::vector<Eigen::Vector3d> HorizontalLinePoints(const PinholeCamera& cam, int lines = 12) {
  std::vector<Eigen::Vector3d> pts;
  for (int l = 0; l < lines; ++l) {
    const double v = 15 + (cam.height - 30) * (l + 0.5) / lines;
    const double y = (v - cam.cy) / cam.fy;
    for (double x = -1.3; x <= 1.3; x += 0.0025) pts.emplace_back(x, y, 1.0);
  }
  return pts;
}

inline std::unique_ptr<TrackingImage> RenderNegative(const PinholeCamera& cam,
                                                     const std::vector<Eigen::Vector3d>& pts,
                                                     const SE3& T_cur_ref, double sigma_px,
                                                     int64_t t_ns = 0) {
  const int W = cam.width, H = cam.height;
  std::vector<float> best(static_cast<size_t>(W) * H, 0.0f);
  const int r = static_cast<int>(std::ceil(4 * sigma_px));
  for (const Eigen::Vector3d& pr : pts) {
    const Eigen::Vector3d p = T_cur_ref * pr;
    if (p.z() <= 1e-3) continue;
    const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
    const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
    for (int y = std::max(0, v0 - r); y <= std::min(H - 1, v0 + r); ++y)
      for (int x = std::max(0, u0 - r); x <= std::min(W - 1, u0 + r); ++x) {
        const double d2 = (x - u) * (x - u) + (y - v) * (y - v);
        float& b = best[static_cast<size_t>(y) * W + x];
        b = std::max(b, static_cast<float>(std::exp(-d2 / (2 * sigma_px * sigma_px))));
      }
  }
  std::vector<float> neg(best.size());
  for (size_t i = 0; i < best.size(); ++i) neg[i] = 255.0f * (1.0f - best[i]);
  return std::make_unique<TrackingImage>(W, H, std::move(neg), std::vector<uint8_t>(), t_ns);
}

// `repeats` events per point at its rounded pixel and its neighbours within
// `radius` px (a (2 radius + 1)^2 footprint: thick edges), spread over
// [t_end - span, t_end] in time order (polarity alternating).
inline EventStream EventsAt(const PinholeCamera& cam, const std::vector<Eigen::Vector3d>& pts,
                            const SE3& T_cur_ref, int64_t t_end_ns, int64_t span_ns, int repeats = 1,
                            int radius = 0) {
  std::vector<std::pair<int, int>> px;
  for (const Eigen::Vector3d& pr : pts) {
    const Eigen::Vector3d p = T_cur_ref * pr;
    if (p.z() <= 1e-3) continue;
    const int u = static_cast<int>(std::lround(cam.fx * p.x() / p.z() + cam.cx));
    const int v = static_cast<int>(std::lround(cam.fy * p.y() / p.z() + cam.cy));
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx) {
        if (u + dx < 0 || v + dy < 0 || u + dx >= cam.width || v + dy >= cam.height) continue;
        px.emplace_back(u + dx, v + dy);
      }
  }
  EventStream ev;
  const size_t n = px.size() * repeats;
  for (size_t i = 0; i < n; ++i) {
    const auto& q = px[i % px.size()];
    const int64_t t = t_end_ns - span_ns + static_cast<int64_t>((span_ns * static_cast<double>(i + 1)) / n);
    ev.Append(static_cast<uint16_t>(q.first), static_cast<uint16_t>(q.second), t,
              static_cast<uint8_t>(i & 1));
  }
  return ev;
}

}  // namespace test_scene
}  // namespace evtrack
