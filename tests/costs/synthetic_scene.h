#pragma once
// Synthetic fixtures for the costs tests and benchmarks (header-only, test
// code). Everything is seeded: the same seed gives the same scene.
//
//  * MakeBlobImage: a smooth negative image (a ripple minus a sum of Gaussians),
//    on which bicubic derivatives are meaningful for finite differences.
//  * MakeEdgeScene: map points on random straight edges of a tilted textured
//    plane about 1 m in front of the current camera, a known T_cur_ref, and
//    negative tracking images rendered from where the points project:
//      TS-like: 255 (1 - exp(-(sqrt(d^2 + 0.25) - 0.5) / 3 px)) of the
//               distance d to the nearest edge: a smooth decaying trail,
//               exponential far away, rounded (no cusp) within 0.5 px;
//      EM-like: an anti-aliased edge image (uniform density along every edge),
//               Gaussian blur (sigma 2 px) b, negative 255 (1 - b / b_line)
//               with b_line the blurred value on an edge.
// Both are 0 on the edges, so the residuals vanish at the true pose (a real
// negative image has a floor there, which slows Gauss-Newton down; these
// fixtures test the residuals and Jacobians, not the representations).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "representations/tracking_image.h"

namespace evtrack {
namespace testing {

inline PinholeCamera SimuCamera() {
  PinholeCamera cam;
  cam.width = 346;
  cam.height = 260;
  cam.fx = cam.fy = 200.0;
  cam.cx = 173.0;
  cam.cy = 130.0;
  return cam;
}

// Separable Gaussian blur (clamped borders) of a w x h float image.
inline std::vector<float> GaussianBlur(const std::vector<float>& in, int w, int h, double sigma, int radius) {
  std::vector<double> k(2 * radius + 1);
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) sum += k[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
  for (double& v : k) v /= sum;
  std::vector<float> tmp(in.size()), out(in.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double acc = 0;
      for (int i = -radius; i <= radius; ++i) acc += k[i + radius] * in[y * w + std::clamp(x + i, 0, w - 1)];
      tmp[y * w + x] = static_cast<float>(acc);
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double acc = 0;
      for (int i = -radius; i <= radius; ++i) acc += k[i + radius] * tmp[std::clamp(y + i, 0, h - 1) * w + x];
      out[y * w + x] = static_cast<float>(acc);
    }
  return out;
}

inline std::unique_ptr<TrackingImage> MakeBlobImage(const PinholeCamera& cam, int num_blobs, uint32_t seed,
                                                    std::vector<uint8_t> valid = {}) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0, cam.width - 1), uy(0, cam.height - 1), us(8, 20), ua(40, 90);
  struct Blob {
    double x, y, s, a;
  };
  std::vector<Blob> blobs;
  for (int i = 0; i < num_blobs; ++i) blobs.push_back({ux(rng), uy(rng), us(rng), ua(rng)});
  std::vector<float> v(static_cast<size_t>(cam.width) * cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      // A low-frequency ripple keeps gradients non-zero between the blobs.
      double val = 200.0 + 25.0 * std::sin(0.07 * x + 0.3) * std::cos(0.05 * y - 0.2);
      for (const auto& b : blobs) {
        const double d2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y);
        val -= b.a * std::exp(-0.5 * d2 / (b.s * b.s));
      }
      v[y * cam.width + x] = static_cast<float>(val);
    }
  return std::make_unique<TrackingImage>(cam.width, cam.height, std::move(v), std::move(valid), 0);
}

// (dist(rng) + offset) for each coordinate, drawn z first, then y, then x.
// One draw per statement: a call's arguments are evaluated in an unspecified
// order (gcc went right to left, clang left to right, so the two compilers
// built different scenes from one seed). z-first is gcc's order, with which
// the figures in the tests were measured.
template <typename Dist, typename Engine>
Eigen::Vector3d RandomVector3(Dist& dist, Engine* rng, double offset = 0.0) {
  const double z = dist(*rng) + offset;
  const double y = dist(*rng) + offset;
  const double x = dist(*rng) + offset;
  return Eigen::Vector3d(x, y, z);
}

enum class ImageKind { kTsLike, kEmLike };

// Negative image rendered from pixel positions `px` of edge points.
inline std::unique_ptr<TrackingImage> RenderEdgeImage(const PinholeCamera& cam,
                                                      const std::vector<Eigen::Vector2d>& px,
                                                      ImageKind kind) {
  const int w = cam.width, h = cam.height;
  std::vector<float> img(static_cast<size_t>(w) * h);
  if (kind == ImageKind::kTsLike) {
    const int R = 20;
    std::vector<float> dist(img.size(), static_cast<float>(R));
    for (const auto& p : px) {
      const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
      for (int y = std::max(0, y0 - R); y <= std::min(h - 1, y0 + R); ++y)
        for (int x = std::max(0, x0 - R); x <= std::min(w - 1, x0 + R); ++x) {
          const float d = static_cast<float>(std::hypot(x - p.x(), y - p.y()));
          float& D = dist[y * w + x];
          D = std::min(D, d);
        }
    }
    // Exponential decay with the distance, rounded at the edge (no cusp):
    // 0 on the edge, smooth, 255 far away.
    for (size_t i = 0; i < img.size(); ++i) {
      const double d = dist[i];
      img[i] = static_cast<float>(255.0 * (1.0 - std::exp(-(std::sqrt(d * d + 0.25) - 0.5) / 3.0)));
    }
  } else {
    // Edge map: every dense edge sample (0.25 px apart) splatted bilinearly
    // (an anti-aliased binary edge image of uniform density along any edge).
    for (const auto& p : px) {
      const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
      const double fx = p.x() - x0, fy = p.y() - y0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int x = x0 + dx, y = y0 + dy;
          if (x >= 0 && y >= 0 && x < w && y < h)
            img[y * w + x] += static_cast<float>(0.25 * (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy));
        }
    }
    const double sigma = 2.0;
    img = GaussianBlur(img, w, h, sigma, 6);
    // b_line = blurred value on a straight edge: 1 / (sqrt(2 pi) sigma).
    // Negative 255 (1 - b / b_line): 0 on an edge (clipped where edges
    // cross), 255 far away.
    const double b_line = 1.0 / (std::sqrt(2.0 * M_PI) * sigma);
    for (float& v : img) v = static_cast<float>(255.0 * std::max(0.0, 1.0 - v / b_line));
  }
  return std::make_unique<TrackingImage>(w, h, std::move(img), std::vector<uint8_t>{}, 0);
}

struct EdgeScene {
  PinholeCamera cam;
  SE3 T_cur_ref;                            // ground truth
  std::vector<Eigen::Vector3d> points_ref;  // map points, reference frame
  std::vector<Eigen::Vector2d> px_cur;      // their true projections
  std::vector<Eigen::Vector2d> edge_px;     // dense samples (0.25 px) of the whole edges
};

// `num_points` points on random edges (segments of random orientation) of the
// plane z = 1 + 0.5 X + 0.3 Y (current frame; depth 0.6 .. 2.7 m), kept 8 px away from the border. The map
// holds points every 1.3 px along the inner part of each edge (6 px in from
// its ends, as a map covers part of what the events show); images are rendered
// from the whole edges (edge_px).
inline EdgeScene MakeEdgeScene(int num_points, uint32_t seed) {
  EdgeScene s;
  s.cam = SimuCamera();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Eigen::Vector3d axis = RandomVector3(uni, &rng, -0.5).normalized();
  s.T_cur_ref = SE3(ExpSO3(axis * (5.0 * M_PI / 180.0)), Eigen::Vector3d(0.05, -0.03, 0.02));
  const SE3 T_ref_cur = s.T_cur_ref.inverse();
  const double border = 8.0;
  while (static_cast<int>(s.points_ref.size()) < num_points) {
    const double ay = border + uni(rng) * (s.cam.height - 1 - 2 * border);  // y first, as RandomVector3
    const double ax = border + uni(rng) * (s.cam.width - 1 - 2 * border);
    const Eigen::Vector2d a(ax, ay);
    const double ang = uni(rng) * M_PI, len = 60.0 + 100.0 * uni(rng);
    const Eigen::Vector2d dir(std::cos(ang), std::sin(ang));
    double end = 0;
    while (end < len && s.cam.InImage((a + end * dir).x(), (a + end * dir).y(), border)) end += 0.25;
    if (end < 20.0) continue;
    for (double l = 0; l < end; l += 0.25) s.edge_px.push_back(a + l * dir);
    for (double l = 6.0; l < end - 6.0 && static_cast<int>(s.points_ref.size()) < num_points; l += 1.3) {
      const Eigen::Vector2d p = a + l * dir;
      const double xn = (p.x() - s.cam.cx) / s.cam.fx, yn = (p.y() - s.cam.cy) / s.cam.fy;
      const double z = 1.0 / (1.0 - 0.5 * xn - 0.3 * yn);  // on z = 1 + 0.5 X + 0.3 Y
      s.px_cur.push_back(p);
      s.points_ref.push_back(T_ref_cur * Eigen::Vector3d(xn * z, yn * z, z));
    }
  }
  return s;
}

// Random pose: rotation up to max_angle_rad, translation up to max_t per axis.
inline SE3 RandomPose(std::mt19937* rng, double max_angle_rad, double max_t) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Eigen::Vector3d axis = RandomVector3(uni, rng).normalized();
  const double ang = max_angle_rad * std::abs(uni(*rng));
  return SE3(ExpSO3(axis * ang), max_t * RandomVector3(uni, rng));
}

// Reference-frame points that project inside [margin, size - 1 - margin] at
// depth 1..3 m under T_cur_ref.
inline std::vector<Eigen::Vector3d> RandomVisiblePoints(const PinholeCamera& cam, const SE3& T_cur_ref, int n,
                                                        double margin, std::mt19937* rng) {
  std::uniform_real_distribution<double> ux(margin, cam.width - 1 - margin),
      uy(margin, cam.height - 1 - margin), uz(1.0, 3.0);
  const SE3 T_ref_cur = T_cur_ref.inverse();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double z = uz(*rng);
    const double u = ux(*rng), v = uy(*rng);
    pts.push_back(T_ref_cur * Eigen::Vector3d((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z));
  }
  return pts;
}

}  // namespace testing
}  // namespace evtrack
