#include "solvers/lean_solver.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace evtrack {

namespace {
// Ceres 2.1 defaults (Solver::Options).
constexpr double kMinRelativeDecrease = 1e-3;
constexpr double kMaxRadius = 1e16;
constexpr double kMinRadius = 1e-32;
constexpr double kMinDiagonal = 1e-6;
constexpr double kMaxDiagonal = 1e32;
constexpr int kMaxConsecutiveInvalidSteps = 5;
}  // namespace

LeanSolverSummary SolveAlignmentLean(const TrackingImage& image, const PinholeCamera& cam,
                                     const std::vector<Eigen::Vector3d>& points_ref,
                                     const PoseParameterization& param, const ceres::LossFunction* loss,
                                     const LeanSolverOptions& options, double* x_io,
                                     const AlignmentNormalEquations* first) {
  const int A = param.ambient_size();
  const ceres::Manifold& manifold = *param.manifold();
  LeanSolverSummary sum;
  const int n = static_cast<int>(points_ref.size());
  LinearizeOptions lin;
  lin.inlier_residual = options.inlier_residual;
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(x_io, A), xc(A), xg(A);
  AlignmentNormalEquations cur, cand;
  if (first != nullptr) {
    cur.cost = first->cost;
    cur.JtJ = first->JtJ;
    cur.Jtr = first->Jtr;
    cur.points_valid = first->points_valid;
    cur.points_inlier = first->points_inlier;
  } else {
    LinearizeAlignment(image, cam, points_ref.data(), n, param, loss, x.data(), lin, &cur);
  }
  sum.initial_cost = sum.final_cost = cur.cost;
  if (!std::isfinite(cur.cost) || !cur.JtJ.allFinite() || !cur.Jtr.allFinite()) {
    sum.termination = "FAILURE";
    sum.message = "Residual and Jacobian evaluation failed.";
    return sum;
  }
  // Jacobi scaling, fixed at iteration 0.
  Vector6d s;
  for (int i = 0; i < 6; ++i) s[i] = 1.0 / (1.0 + std::sqrt(cur.JtJ(i, i)));
  Matrix6d Hs;
  Vector6d gs;
  double gmax = 0.0;
  auto prepare = [&](const AlignmentNormalEquations& ne) {
    Hs = s.asDiagonal() * ne.JtJ * s.asDiagonal();
    gs = s.cwiseProduct(ne.Jtr);
    const Vector6d minus_g = -ne.Jtr;
    manifold.Plus(x.data(), minus_g.data(), xg.data());
    gmax = (x - xg).lpNorm<Eigen::Infinity>();
  };
  prepare(cur);
  double x_norm = x.norm();
  double radius = options.initial_trust_region_radius, decrease_factor = 2.0;
  bool successful = true;  // iteration 0 counts as successful
  int iteration = 0, invalid_in_row = 0;
  Vector6d diagonal = Vector6d::Zero();
  bool reuse_diagonal = false;
  for (;;) {
    // FinalizeIterationAndCheckIfMinimizerCanContinue: iteration `iteration` is recorded.
    sum.iterations = iteration;
    if (iteration >= options.max_iterations) {
      sum.termination = "NO_CONVERGENCE";
      sum.message = "Maximum number of iterations reached.";
      break;
    }
    if (successful && gmax <= options.gradient_tolerance) {
      sum.termination = "CONVERGENCE";
      sum.message = "Gradient tolerance reached.";
      break;
    }
    if (radius <= kMinRadius) {
      sum.termination = "CONVERGENCE";
      sum.message = "Minimum trust region radius reached.";
      break;
    }
    ++iteration;
    // Levenberg-Marquardt step on the scaled normal equations.
    if (!reuse_diagonal) diagonal = Hs.diagonal().cwiseMax(kMinDiagonal).cwiseMin(kMaxDiagonal);
    reuse_diagonal = true;
    Matrix6d Hd = Hs;
    Hd.diagonal() += diagonal / radius;
    const Eigen::LLT<Matrix6d> llt(Hd);
    Vector6d z = Vector6d::Constant(std::numeric_limits<double>::quiet_NaN());
    if (llt.info() == Eigen::Success) z = -llt.solve(gs);
    const double model_change = -(z.dot(gs) + 0.5 * z.dot(Hs * z));
    if (!z.allFinite() || !(model_change > 0.0)) {  // invalid step (or linear solver failure)
      if (++invalid_in_row >= kMaxConsecutiveInvalidSteps) {
        sum.termination = "FAILURE";
        sum.message = "Number of consecutive invalid steps more than 5.";
        break;
      }
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      successful = false;
      continue;
    }
    invalid_in_row = 0;
    const Vector6d delta = s.cwiseProduct(z);
    double cand_cost = std::numeric_limits<double>::max();
    if (manifold.Plus(x.data(), delta.data(), xc.data())) {
      LinearizeAlignment(image, cam, points_ref.data(), n, param, loss, xc.data(), lin, &cand);
      if (std::isfinite(cand.cost) && cand.JtJ.allFinite() && cand.Jtr.allFinite()) cand_cost = cand.cost;
    }
    const double step_norm = (x - xc).norm();
    if (step_norm <= options.parameter_tolerance * (x_norm + options.parameter_tolerance)) {
      sum.termination = "CONVERGENCE";
      sum.message = "Parameter tolerance reached.";
      sum.iterations = iteration - 1;
      break;
    }
    if (std::abs(cur.cost - cand_cost) <= options.function_tolerance * cur.cost) {
      sum.termination = "CONVERGENCE";
      sum.message = "Function tolerance reached.";
      sum.iterations = iteration - 1;
      break;
    }
    const double rho = cand_cost >= std::numeric_limits<double>::max()
                           ? std::numeric_limits<double>::lowest()
                           : (cur.cost - cand_cost) / model_change;
    if (rho > kMinRelativeDecrease) {
      x = xc;
      x_norm = x.norm();
      std::swap(cur, cand);
      prepare(cur);
      radius = std::min(kMaxRadius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
      decrease_factor = 2.0;
      reuse_diagonal = false;
      successful = true;
    } else {
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      successful = false;
    }
  }
  Eigen::Map<Eigen::VectorXd>(x_io, A) = x;
  sum.final_cost = cur.cost;
  if (options.inlier_residual >= 0.0 && cur.points_inlier >= 0) {
    sum.points_valid = cur.points_valid;
    sum.points_inlier = cur.points_inlier;
  }
  return sum;
}

LeanSolverSummary SolveAlignmentEsvoBatched(const TrackingImage& image, const PinholeCamera& cam,
                                            const std::vector<Eigen::Vector3d>& points_ref,
                                            const PoseParameterization& param,
                                            const ceres::LossFunction* loss,
                                            const EsvoBatchedOptions& options, double* x_io) {
  CHECK_GT(options.batch_size, 0);
  const int A = param.ambient_size();
  const ceres::Manifold& manifold = *param.manifold();
  const int n = static_cast<int>(points_ref.size());
  LeanSolverSummary sum;
  LinearizeOptions cost_only;
  cost_only.normal = false;
  AlignmentNormalEquations ne, cand;
  LinearizeAlignment(image, cam, points_ref.data(), n, param, loss, x_io, cost_only, &ne);
  sum.initial_cost = sum.final_cost = ne.cost;
  if (!std::isfinite(ne.cost)) {
    sum.termination = "FAILURE";
    sum.message = "Residual evaluation failed.";
    return sum;
  }
  const int bs = std::min(options.batch_size, n);
  const int n_batches = bs > 0 ? n / bs : 0;
  if (n_batches == 0) {
    sum.termination = "FAILURE";
    sum.message = "No points.";
    return sum;
  }
  LinearizeOptions lin;
  lin.esvo_weighting = true;
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(x_io, A), xc(A);
  sum.termination = "NO_CONVERGENCE";
  sum.message = "Maximum number of iterations reached.";
  for (int k = 0; k < options.max_iterations; ++k) {
    const Eigen::Vector3d* batch = points_ref.data() + static_cast<size_t>(k % n_batches) * bs;
    LinearizeAlignment(image, cam, batch, bs, param, loss, x.data(), lin, &ne);
    if (!std::isfinite(ne.cost) || !ne.JtJ.allFinite() || !ne.Jtr.allFinite()) {
      sum.termination = "FAILURE";
      sum.message = "Residual and Jacobian evaluation failed.";
      break;
    }
    bool stepped = false;
    double mu = 0.0;
    for (int attempt = 0; attempt < 10 && !stepped; ++attempt, mu = mu == 0.0 ? 1e-4 : 10.0 * mu) {
      Matrix6d H = ne.JtJ;
      H.diagonal() *= 1.0 + mu;
      const Eigen::LDLT<Matrix6d> ldlt(H);
      if (ldlt.info() != Eigen::Success) continue;
      const Vector6d delta = -ldlt.solve(ne.Jtr);
      if (!delta.allFinite() || !manifold.Plus(x.data(), delta.data(), xc.data())) continue;
      LinearizeAlignment(image, cam, batch, bs, param, loss, xc.data(), cost_only, &cand);
      if (!(cand.cost < ne.cost)) continue;
      stepped = true;
    }
    if (!stepped) {
      sum.termination = "CONVERGENCE";
      sum.message = "No step decreases the batch cost.";
      break;
    }
    sum.iterations = k + 1;
    const double step_norm = (x - xc).norm();
    const double x_norm = x.norm();
    x = xc;
    if (step_norm <= options.parameter_tolerance * (x_norm + options.parameter_tolerance)) {
      sum.termination = "CONVERGENCE";
      sum.message = "Parameter tolerance reached.";
      break;
    }
  }
  Eigen::Map<Eigen::VectorXd>(x_io, A) = x;
  LinearizeAlignment(image, cam, points_ref.data(), n, param, loss, x_io, cost_only, &ne);
  sum.final_cost = ne.cost;
  return sum;
}

}  // namespace evtrack
