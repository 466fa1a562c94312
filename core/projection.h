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
#include <Eigen/Core>

#include "core/camera.h"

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

}  // namespace evtrack
