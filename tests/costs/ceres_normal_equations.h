#pragma once
// The Gauss-Newton terms Ceres itself forms for the alignment problem of
// `pts` at ambient x (one residual block per point, Ceres applying the loss;
// Problem::Evaluate): cost, J^T J and the gradient J^T r in the tangent of
// param.manifold(). The reference of LinearizeAlignment in the tests.
#include <ceres/problem.h>

#include <vector>

#include "costs/alignment_cost.h"

namespace evtrack {
namespace testing {

struct CeresNormalEquations {
  double cost = 0.0;
  Matrix6d JtJ = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
};

inline CeresNormalEquations CeresAlignmentNormalEquations(
    const TrackingImage& image, const PinholeCamera& cam, const std::vector<Eigen::Vector3d>& pts,
    const PoseParameterization& param, const ceres::LossFunction* loss, std::vector<double> x) {
  ceres::Problem problem(AlignmentProblemOptions());
  AlignmentCostOptions co;
  co.points_per_block = 1;  // Ceres applies the loss itself
  AddAlignmentResiduals(image, cam, pts, param, loss, co, x.data(), &problem);
  CeresNormalEquations out;
  std::vector<double> g;
  ceres::CRSMatrix J;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &out.cost, nullptr, &g, &J);
  Eigen::MatrixXd Jd = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r)
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) Jd(r, J.cols[k]) = J.values[k];
  out.JtJ = Jd.transpose() * Jd;
  out.g = Eigen::Map<const Vector6d>(g.data());
  return out;
}

}  // namespace testing
}  // namespace evtrack
