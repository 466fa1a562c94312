#pragma once
// The pose parameter block of the tracker: T_cur_ref, which maps points of the
// reference (map) frame into the current (rectified left) camera frame,
// p_cur = R_cur_ref * p_ref + t_cur_ref (metres).
//
// Every parameterisation stores the block as [rotation parameters; t_cur_ref]
// (translation always in the LAST three doubles) and comes with a
// ceres::Manifold of tangent size 6. Selected by name (YAML):
//
//  name     ambient (doubles)            tangent delta (order)     Plus(x, delta)
//  -------  ---------------------------  ------------------------  ---------------------------------------
//  se3      7: [qx qy qz qw; t]          [rho; phi]  (se(3))        T * Exp(delta)      RIGHT perturbation,
//                                                                   Exp = se(3) exp of core/geometry.h
//  so3xr3   7: [qx qy qz qw; t]          [dq; dt]                   q <- [cos|dq|, sin|dq| dq/|dq|] (x) q,
//                                        (Ceres ProductManifold<    t <- t + dt: LEFT rotation by the angle
//                                         EigenQuaternion, R^3>)    2|dq| (Ceres' convention: dq is HALF
//                                                                   the rotation vector), additive t
//  euler    6: [roll pitch yaw; t]       [d_rpy; dt]                plain addition (EuclideanManifold<6>);
//                                                                   RPY as core/geometry.h, R = Rz Ry Rx
//                                                                   (singular at pitch = +-90 deg)
//  cayley   6: [c; t], R = Cayley(c)     [dc; dt]                   T <- (Cayley(dc), dt) * T: LEFT
//                                                                   composition, as ESVO's increment
//                                                                   (rotation by 2 atan|dc|; singular at
//                                                                   rotations of 180 deg)
//
// Quaternions are unit quaternions in Eigen memory order (x, y, z, w). The
// CANONICAL tangent (core/geometry.h) is the left perturbation
// T(xi) = Exp(xi) * T_cur_ref, xi = [rho; phi]; CanonicalJacobian() maps any
// ambient Jacobian into it: J_canonical = J_ambient * CanonicalJacobian(x).
//
// Objects are immutable after construction and safe to share between threads
// and problems; the manifold is owned by the object and must outlive every
// ceres::Problem that uses it (add it with
// Problem::Options::manifold_ownership = DO_NOT_TAKE_OWNERSHIP).
#include <ceres/manifold.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry.h"

namespace evtrack {

class PoseParameterization {
 public:
  virtual ~PoseParameterization() = default;
  virtual std::string name() const = 0;                     // "se3", "so3xr3", "euler", "cayley"
  virtual int ambient_size() const = 0;                     // doubles in the parameter block
  int rotation_size() const { return ambient_size() - 3; }  // 4 (quaternion) or 3

  // The Ceres manifold of the block (tangent size 6), owned by this object.
  virtual ceres::Manifold* manifold() const = 0;

  virtual void FromPose(const SE3& T_cur_ref, double* x) const = 0;
  virtual SE3 ToPose(const double* x) const = 0;

  // R(x) and, if dR != null, the derivatives dR[k] = dR/dx_k for the
  // rotation_size() rotation parameters (3 or 4 matrices). For quaternions R
  // is the unit-quaternion polynomial I + 2w[v]x + 2[v]x^2 (only its
  // derivatives along the unit sphere are meaningful).
  virtual void Rotation(const double* x, Eigen::Matrix3d* R, Eigen::Matrix3d* dR) const = 0;

  // p_cur = T(x) * p_ref and, if dp_dx != null, its 3 x ambient_size Jacobian
  // (row-major).
  void TransformPoint(const double* x, const Eigen::Vector3d& p_ref, Eigen::Vector3d* p_cur,
                      double* dp_dx) const;

  // Jacobian (ambient_size x 6, row-major) of x w.r.t. the canonical tangent
  // xi at x: dx/dxi of x(Exp(xi) * T(x)) at xi = 0.
  void CanonicalJacobian(const double* x, double* dx_dxi) const;

 protected:
  // d(rotation params)/d(phi) for R <- Exp(phi) * R at phi = 0,
  // rotation_size() x 3, row-major.
  virtual void RotationCanonicalJacobian(const double* x, double* dr_dphi) const = 0;
};

// Throws evtrack::Error listing the valid names for an unknown name.
std::unique_ptr<PoseParameterization> CreatePoseParameterization(const std::string& name);
std::vector<std::string> PoseParameterizationNames();

}  // namespace evtrack
