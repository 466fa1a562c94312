#pragma once
// Factors on pose blocks, for windowed estimators (solvers/window/): a
// constant-velocity prior on SE(3) over three consecutive poses and a prior on
// one pose. Each is a ceres::CostFunction on pose parameter blocks of any
// PoseParameterization (costs/pose_parameterization.h; ambient layout of the
// param), with analytic Jacobians.
//
// Poses: the blocks hold T_cam_anchor (the rectified left camera of a frame,
// from one anchor frame shared by the whole window). Errors are in the
// CANONICAL tangent (core/geometry.h: left perturbation in the camera frame,
// xi = [rho; phi], metres then radians): each residual is formed from
// Log(T_a T_b^-1)-type relative poses, so it does not depend on the anchor.
// A factor's canonical Jacobian dr/deps (T <- Exp(eps) T) is mapped to the
// ambient one with AmbientFromCanonical; the tangent Jacobian Ceres uses is
// then dr/deps * TangentFromCanonical (costs/alignment_cost.h).
//
// Noise model of the constant-velocity prior: white-noise acceleration (the
// "constant velocity" Gaussian-process prior, Barfoot 2017, 11.3): the body
// twist nu(t) = [v; w] of the camera (T_anchor_cam(t + dt) = T_anchor_cam(t)
// Exp(dt nu)) is a Wiener process with power spectral densities q_trans =
// sigma_acc_trans^2 (m^2/s^3) and q_rot = sigma_acc_rot^2 (rad^2/s^3) per
// axis. The mean twist over an interval dt is Log(T_cam_prev_cam_next) / dt;
// for two adjacent intervals a then b the difference of their mean twists has
// covariance q (dt_a + dt_b) / 3 per axis (Var((1/T) int_0^T W) = q T / 3 on
// each side, independent increments). The residual is
//   r = sqrt(weight * Info) (Log(T_k T_k+1^-1) / dt_b - Log(T_k-1 T_k^-1) / dt_a),
//   Info = diag(3 / (q (dt_a + dt_b))),
// 6 residuals in units of sqrt(information) (dimensionless); weight scales
// the information (1 = the noise model as stated).
#include <ceres/cost_function.h>

#include <Eigen/Core>

#include "core/geometry.h"
#include "costs/pose_parameterization.h"

namespace evtrack {

// Ambient Jacobian (rows x ambient_size, row-major) from the canonical one
// (rows x 6, row-major) at x: J_amb = J_can * pinv(dx/dxi), so that
// J_amb * dx/dxi = J_can (the tangent Jacobian is exact for any manifold).
void AmbientFromCanonical(const PoseParameterization& param, const double* x, const double* J_can, int rows,
                          double* J_amb);

// White-noise-acceleration model of ConstantVelocityPriorCost.
struct WhiteNoiseAcceleration {
  double sigma_acc_trans = 1.0;  // m / s^2 / sqrt(Hz)
  double sigma_acc_rot = 1.0;    // rad / s^2 / sqrt(Hz)
  // sqrt of the information (diagonal, [rho; phi]) of the mean-twist
  // difference for adjacent intervals dt_a, dt_b (s, > 0).
  Vector6d SqrtInformation(double dt_a, double dt_b) const;
};

// Three pose blocks T_{k-1}, T_k, T_{k+1} (stamps t_{k-1} < t_k < t_{k+1}).
// sqrt_info: 6 diagonal entries (e.g. sqrt(weight) *
// WhiteNoiseAcceleration::SqrtInformation(dt_a, dt_b)). `param` must outlive
// the cost.
class ConstantVelocityPriorCost final : public ceres::CostFunction {
 public:
  ConstantVelocityPriorCost(const PoseParameterization& param, double dt_a, double dt_b,
                            const Vector6d& sqrt_info);
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override;
  // Residual and canonical Jacobians (6 x 6 each, may be null) from poses.
  void Compute(const SE3& T_prev, const SE3& T_cur, const SE3& T_next, Vector6d* r, Matrix6d* J_prev,
               Matrix6d* J_cur, Matrix6d* J_next) const;

 private:
  const PoseParameterization& param_;
  double dt_a_, dt_b_;
  Vector6d sqrt_info_;
};

// One pose block T: r = sqrt_info .* Log(T T_prior^-1) (6 residuals).
class PosePriorCost final : public ceres::CostFunction {
 public:
  PosePriorCost(const PoseParameterization& param, const SE3& T_prior, const Vector6d& sqrt_info);
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override;

 private:
  const PoseParameterization& param_;
  SE3 T_prior_;
  Vector6d sqrt_info_;
};

}  // namespace evtrack
