#include "costs/pose_factors.h"

#include <glog/logging.h>

#include <Eigen/Dense>
#include <cmath>

namespace evtrack {

using RowMatX6 = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void AmbientFromCanonical(const PoseParameterization& param, const double* x, const double* J_can, int rows,
                          double* J_amb) {
  const int A = param.ambient_size();
  RowMatX6 C(A, 6);
  param.CanonicalJacobian(x, C.data());
  // pinv(C) = (C^T C)^-1 C^T (C has full column rank 6 on every manifold).
  const Eigen::Matrix<double, 6, Eigen::Dynamic> pinv = (C.transpose() * C).ldlt().solve(C.transpose());
  Eigen::Map<RowMatX>(J_amb, rows, A) = Eigen::Map<const RowMatX6>(J_can, rows, 6) * pinv;
}

Vector6d WhiteNoiseAcceleration::SqrtInformation(double dt_a, double dt_b) const {
  CHECK(dt_a > 0.0 && dt_b > 0.0) << "intervals must be positive";
  const double span = dt_a + dt_b;
  Vector6d s;
  s.head<3>().setConstant(std::sqrt(3.0 / (sigma_acc_trans * sigma_acc_trans * span)));
  s.tail<3>().setConstant(std::sqrt(3.0 / (sigma_acc_rot * sigma_acc_rot * span)));
  return s;
}

ConstantVelocityPriorCost::ConstantVelocityPriorCost(const PoseParameterization& param, double dt_a,
                                                     double dt_b, const Vector6d& sqrt_info)
    : param_(param), dt_a_(dt_a), dt_b_(dt_b), sqrt_info_(sqrt_info) {
  CHECK(dt_a > 0.0 && dt_b > 0.0);
  set_num_residuals(6);
  for (int i = 0; i < 3; ++i) mutable_parameter_block_sizes()->push_back(param.ambient_size());
}

void ConstantVelocityPriorCost::Compute(const SE3& T_prev, const SE3& T_cur, const SE3& T_next, Vector6d* r,
                                        Matrix6d* J_prev, Matrix6d* J_cur, Matrix6d* J_next) const {
  // D_a = T_prev T_cur^-1 = T_camprev_camcur (motion over a, in cam_prev);
  // D_b = T_cur T_next^-1. Left perturbations: Exp(e) T_prev moves D_a to
  // Exp(e) D_a; Exp(e) T_cur moves D_a to D_a Exp(-e) and D_b to Exp(e) D_b.
  const Vector6d xi_a = (T_prev * T_cur.inverse()).Log();
  const Vector6d xi_b = (T_cur * T_next.inverse()).Log();
  *r = sqrt_info_.asDiagonal() * (xi_b / dt_b_ - xi_a / dt_a_);
  const auto L = sqrt_info_.asDiagonal();
  if (J_prev) *J_prev = -(L * LeftJacobianInvSE3(xi_a)) / dt_a_;
  if (J_cur) *J_cur = L * (LeftJacobianInvSE3(xi_b) / dt_b_ + RightJacobianInvSE3(xi_a) / dt_a_);
  if (J_next) *J_next = -(L * RightJacobianInvSE3(xi_b)) / dt_b_;
}

bool ConstantVelocityPriorCost::Evaluate(double const* const* x, double* residuals,
                                         double** jacobians) const {
  const SE3 T_prev = param_.ToPose(x[0]), T_cur = param_.ToPose(x[1]), T_next = param_.ToPose(x[2]);
  Vector6d r;
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> J[3];
  Matrix6d Jc[3];
  const bool want = jacobians != nullptr;
  Compute(T_prev, T_cur, T_next, &r, want ? &Jc[0] : nullptr, want ? &Jc[1] : nullptr,
          want ? &Jc[2] : nullptr);
  Eigen::Map<Vector6d>{residuals} = r;
  if (!want) return r.allFinite();
  for (int i = 0; i < 3; ++i) {
    if (jacobians[i] == nullptr) continue;
    J[i] = Jc[i];
    AmbientFromCanonical(param_, x[i], J[i].data(), 6, jacobians[i]);
  }
  return r.allFinite();
}

PosePriorCost::PosePriorCost(const PoseParameterization& param, const SE3& T_prior, const Vector6d& sqrt_info)
    : param_(param), T_prior_(T_prior), sqrt_info_(sqrt_info) {
  set_num_residuals(6);
  mutable_parameter_block_sizes()->push_back(param.ambient_size());
}

bool PosePriorCost::Evaluate(double const* const* x, double* residuals, double** jacobians) const {
  const Vector6d xi = (param_.ToPose(x[0]) * T_prior_.inverse()).Log();
  Eigen::Map<Vector6d>{residuals} = sqrt_info_.asDiagonal() * xi;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    const Eigen::Matrix<double, 6, 6, Eigen::RowMajor> J = sqrt_info_.asDiagonal() * LeftJacobianInvSE3(xi);
    AmbientFromCanonical(param_, x[0], J.data(), 6, jacobians[0]);
  }
  return xi.allFinite();
}

}  // namespace evtrack
