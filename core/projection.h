#pragma once
// The one rectified (distortion-free pinhole) projection of evtrack, with its
// Jacobian, used by the alignment cost, the degeneracy analyser, the point
// selection, the snapshots and the mapper.
//
//   pi(p) = (fx X / Z + cx, fy Y / Z + cy)      (x = column, y = row, pixels)
//   d pi / d p = [fx / Z, 0, -fx X / Z^2;
//                 0, fy / Z, -fy Y / Z^2]
//
// A point is projectable iff Z >= kMinDepth (metres): behind the camera or
// closer than 1 mm it has no pixel. Every caller uses this one depth test.
//
// ProjectRectifiedBatch below is the same projection for many points at one
// pose, in structure of arrays (the lean linearisation, the point selection).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "core/camera.h"
#include "core/map.h"

namespace evtrack {

inline constexpr double kMinDepth = 1e-3;  // metres

// Pixel of camera-frame point p; false (u, v untouched) if Z < kMinDepth.
inline bool ProjectRectified(const PinholeCamera& cam, const Eigen::Vector3d& p, double* u, double* v) {
  if (!(p.z() >= kMinDepth)) return false;
  const double iz = 1.0 / p.z();
  *u = cam.fx * p.x() * iz + cam.cx;
  *v = cam.fy * p.y() * iz + cam.cy;
  return true;
}

// d pi / d p at p (Z >= kMinDepth).
inline Eigen::Matrix<double, 2, 3> ProjectRectifiedJacobian(const PinholeCamera& cam,
                                                            const Eigen::Vector3d& p) {
  const double iz = 1.0 / p.z();
  Eigen::Matrix<double, 2, 3> J;
  J << cam.fx * iz, 0.0, -cam.fx * p.x() * iz * iz, 0.0, cam.fy * iz, -cam.fy * p.y() * iz * iz;
  return J;
}

// Chain rule through pi: given the image gradient (gu, gv) = dI/d(u, v) at
// pi(p), returns dI/dp = (gu, gv) * d pi / d p, without forming the matrix
// (the hot path of the alignment residual).
inline Eigen::Vector3d PullBackImageGradient(const PinholeCamera& cam, const Eigen::Vector3d& p, double gu,
                                             double gv) {
  const double iz = 1.0 / p.z();
  const double a = gu * cam.fx * iz, b = gv * cam.fy * iz;
  return Eigen::Vector3d(a, b, -(a * p.x() + b * p.y()) * iz);
}

// The outputs of ProjectRectifiedBatch: caller-owned arrays of n entries
// each; a null array is not written (inside and pixel are required).
struct ProjectedPoints {
  // p_cam = R p + t, as Eigen evaluates it (not masked: a non-finite point
  // gives a non-finite p_cam).
  double* x = nullptr;
  double* y = nullptr;
  double* z = nullptr;
  // The pixel of ProjectRectified, bit for bit, if inside; 0 otherwise (no
  // NaN, no value of a point behind the camera).
  double* u = nullptr;
  double* v = nullptr;
  // Index y * width + x of the nearest pixel (TrackingImage::IsValid's
  // rounding) if inside, 0 otherwise: always a valid index.
  int32_t* pixel = nullptr;
  // 1 iff ProjectRectified succeeds (Z >= kMinDepth) and the pixel lies in
  // [0, width - 1] x [0, height - 1] (IsValid without the mask), else 0.
  uint8_t* inside = nullptr;
};

// ProjectRectified(cam, R * p_i + t) for n points, in one branch-free pass
// the compiler vectorises: x86-64 baseline, x86-64-v3 (AVX2) and -v4
// (AVX-512) clones picked at run time, every clone's bits the baseline's
// (-ffp-contract=off, core/CMakeLists.txt). R * p + t in the order Eigen 3.4
// evaluates Matrix3d * Vector3d on the x86-64 baseline (rows 0 and 1 as one
// packet, ((R00 a + R01 b) + R02 c); row 2 by its scalar reduction,
// R20 a + (R21 b + R22 c)), so every output equals the scalar code's
// (tests/core/projection_test.cc). The points: packed Vector3d, or the
// world points of a map (MapPoint::p_world, in place: no copy).
void ProjectRectifiedBatch(const Eigen::Vector3d* points, size_t n, const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& t, const PinholeCamera& cam, int width, int height,
                           const ProjectedPoints& out);
void ProjectRectifiedBatch(const MapPoint* points, size_t n, const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& t, const PinholeCamera& cam, int width, int height,
                           const ProjectedPoints& out);

}  // namespace evtrack
