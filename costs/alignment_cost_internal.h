#pragma once
// Internals of costs/alignment_cost.cc shared with the autodiff twin
// (costs/alignment_cost_autodiff.cc) and the tests. Not a public API.
#include <ceres/cost_function.h>

#include "core/camera.h"
#include "costs/pose_parameterization.h"
#include "representations/tracking_image.h"

namespace evtrack {
namespace internal {

// The raw alignment residuals (no loss) of points[0..n) as an autodiff cost
// function: n residuals, one parameter block of param.ambient_size().
// All references must outlive the returned object (caller owns it).
ceres::CostFunction* CreateAutodiffAlignmentCost(const TrackingImage& image, const PinholeCamera& cam,
                                                 const Eigen::Vector3d* points, int n,
                                                 const PoseParameterization& param);

// The same, analytic (ceres::SizedCostFunction<1, A> for n == 1).
ceres::CostFunction* CreateAnalyticAlignmentCost(const TrackingImage& image, const PinholeCamera& cam,
                                                 const Eigen::Vector3d* points, int n,
                                                 const PoseParameterization& param);

// Ceres' Corrector (internal/ceres/corrector.cc) for one scalar residual r
// with Jacobian row J (length `cols`, may be null): r <- scaling r,
// J <- sqrt(rho') (1 - alpha) J. Returns rho(r^2).
double CorrectResidual(const ceres::LossFunction& loss, double* r, double* J, int cols);

}  // namespace internal
}  // namespace evtrack
