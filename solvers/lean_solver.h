#pragma once
// The lean tracking solver: Levenberg-Marquardt on the 6x6 normal equations of
// the alignment cost (costs/alignment_cost.h, LinearizeAlignment: the same
// residuals, dr/dp and robust corrector as the Ceres cost), without Ceres'
// problem machinery. It transcribes the trust-region loop of Ceres 2.1
// (internal/ceres/trust_region_minimizer.cc, levenberg_marquardt_strategy.cc)
// for one parameter block with DENSE_NORMAL_CHOLESKY and default options:
//  * Jacobi scaling s_i = 1 / (1 + sqrt((J^T J)_ii)) from iteration 0;
//  * step: (S J^T J S + diag(clamp(diag(S J^T J S), 1e-6, 1e32)) / radius) z
//    = -S J^T r, delta = S z, x <- Plus(x, delta) on param.manifold();
//  * step quality rho = (cost - cost_new) / model decrease; accepted if
//    rho > 1e-3: radius /= max(1/3, 1 - (2 rho - 1)^3) (<= 1e16); rejected:
//    radius /= f, f *= 2; a non-positive model decrease is an invalid step
//    (5 in a row: FAILURE);
//  * stops: iterations == max_iterations (NO_CONVERGENCE); |x - x_new| <=
//    ptol (|x| + ptol) or |cost - cost_new| <= ftol cost (CONVERGENCE, the
//    candidate NOT taken and its iteration not counted, as Ceres);
//    |x - Plus(x, -g)|_inf <= gtol after a successful step (CONVERGENCE).
// So on the same frame it takes Ceres' steps up to rounding: same solution
// and iteration count (tests/solvers/lean_solver_test.cc).
//
// One evaluation per iteration: at a candidate pose residuals, Jacobian and
// cost are formed in one pass (the Jacobian is kept if the step is accepted).
#include <ceres/loss_function.h>

#include <string>
#include <vector>

#include "costs/alignment_cost.h"

namespace evtrack {

struct LeanSolverOptions {
  int max_iterations = 10;
  double function_tolerance = 1e-3;
  double parameter_tolerance = 1e-6;
  double gradient_tolerance = 1e-12;
  double initial_trust_region_radius = 1e4;
  double inlier_residual = -1.0;  // >= 0: count inliers at the solution (LinearizeOptions)
};

struct LeanSolverSummary {
  int iterations = 0;  // as Ceres counts them: summary.iterations.size() - 1
  double initial_cost = 0.0;
  double final_cost = 0.0;
  std::string termination = "NO_CONVERGENCE";  // CONVERGENCE | NO_CONVERGENCE | FAILURE (Ceres' names)
  std::string message;
  // At the solution, if options.inlier_residual >= 0 (and `first`, when the
  // solution is the initial pose, counted them): else -1.
  int points_valid = -1, points_inlier = -1;
};

// Minimises the alignment cost over ambient x (in/out, layout of `param`).
// first: optional linearisation at the initial x (normal equations, e.g. the
// one the degeneracy check was computed from); null = evaluate here.
LeanSolverSummary SolveAlignmentLean(const TrackingImage& image, const PinholeCamera& cam,
                                     const std::vector<Eigen::Vector3d>& points_ref,
                                     const PoseParameterization& param, const ceres::LossFunction* loss,
                                     const LeanSolverOptions& options, double* x,
                                     const AlignmentNormalEquations* first = nullptr);

// ESVO's iteration scheme (ESVO_NOTES.md, "Tracker"), on this project's
// residual and exact Jacobian (not ESVO's Sobel gradient and small-motion
// projection Jacobian): the points in the given order form batches of
// batch_size (a trailing partial batch dropped unless there is less than one
// full batch); outer iteration k linearises batch k mod n_batches at the
// current pose, ESVO-weighted (LinearizeOptions::esvo_weighting), and takes
// ONE damped Gauss-Newton step on it in the tangent of param.manifold():
// (H + mu diag(H)) delta = -g with mu = 0 first (Eigen's LM starts with a
// trust region far larger than a tracking step) and mu = 1e-4, 1e-3, ... up to
// 10 tries until the batch's robust cost decreases (no decrease: stop,
// CONVERGENCE). Stops after max_iterations steps (NO_CONVERGENCE) or on a
// step |x - x_new| <= ptol (|x| + ptol) (CONVERGENCE, step taken). ftol is
// ignored, as ESVO ignores the relative-reduction status. initial/final cost
// are over ALL points (two cost-only passes). 300 points per step instead of
// all of them: the cheap scheme, for comparison with the reference.
struct EsvoBatchedOptions {
  int max_iterations = 10;
  double parameter_tolerance = 1e-6;
  int batch_size = 300;
};
LeanSolverSummary SolveAlignmentEsvoBatched(const TrackingImage& image, const PinholeCamera& cam,
                                            const std::vector<Eigen::Vector3d>& points_ref,
                                            const PoseParameterization& param,
                                            const ceres::LossFunction* loss,
                                            const EsvoBatchedOptions& options, double* x);

}  // namespace evtrack
