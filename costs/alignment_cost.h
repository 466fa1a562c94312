#pragma once
// 3D-2D alignment of a semi-dense map onto a negative tracking image.
//
// Residual per map point (1 residual, intensity units 0..255):
//   p_cur = T_cur_ref(x) * p_ref_i            (metres, current rectified left camera)
//   (u, v) = pi(p_cur) = (fx X/Z + cx, fy Y/Z + cy)   (x = column, y = row)
//   r_i = min(Ibar(u, v), 255)                (bicubic, TrackingImage::Sample)
// pi and the depth test are core/projection.h's. A point behind the camera
// (Z < kMinDepth) or projecting outside the image or
// its valid mask gives r_i = kBlankResidual = 255 (the value of a blank area)
// and a zero Jacobian. In-image values are clamped to <= 255 (Catmull-Rom can
// overshoot next to steps), so leaving the image never lowers the cost. The
// same cost serves TS and EM tracking images.
//
// Residual blocks: points_per_block = 1 gives one ceres::SizedCostFunction<1, A>
// per point and Ceres applies `loss`. points_per_block = n > 1 groups n points
// per block; the block applies `loss` to each point itself exactly as Ceres'
// Corrector does (same residuals, Jacobians), and attaches a pass-through loss
// so that the cost Ceres sees is exactly sum_i 0.5 rho(r_i^2). Both give the
// same iterations, cost and solution (up to summation order). With blocks > 1
// and a loss, Problem::Evaluate(apply_loss_function = false) and
// Solver::Options::check_gradients are not supported (the loss is inside the
// block); use EvaluateAlignment() for unweighted residuals.
//
// Blocks of > 1 point keep the samples of the last pose they were evaluated
// at (a Jacobian request at the same pose reuses them), so one problem must
// not be evaluated from two threads at once (Ceres never does that).
//
// Ownership and lifetime: `image`, `cam`, `points_ref`, `param`, `loss` and `x`
// must outlive the problem. The problem takes ownership of the cost functions
// and must NOT take ownership of losses or manifolds: create it with
// AlignmentProblemOptions() (or set loss_function_ownership and
// manifold_ownership to DO_NOT_TAKE_OWNERSHIP yourself).
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/projection.h"
#include "costs/pose_parameterization.h"
#include "representations/tracking_image.h"

namespace evtrack {

inline constexpr double kBlankResidual = 255.0;

struct AlignmentCostOptions {
  // 1 = one residual block per point (Ceres applies the loss); > 1: blocks of
  // that many points apply the loss per point themselves. Default from
  // bench_costs (2000 points, 10 LM iterations, analytic, Huber): 1.9 ms CPU
  // with 50 per block vs 5.3 ms with 1 per block; 100 / 300 per block are
  // within noise of 50.
  int points_per_block = 50;
  bool autodiff = false;  // the autodiff twin (tests, benchmarks)
  bool Check(std::string* why) const;
};

// Problem options for AddAlignmentResiduals: takes ownership of cost
// functions only; fast removal off.
ceres::Problem::Options AlignmentProblemOptions();

// Solver options that suit one tracking frame: DENSE_NORMAL_CHOLESKY (explicit),
// Levenberg-Marquardt, num_threads = 1, silent, at most `max_iterations`.
ceres::Solver::Options AlignmentSolverOptions(int max_iterations);

// Adds the residuals of all points on parameter block `x` (ambient layout of
// `param`; the block is added with param.manifold() if it is new). `loss` may be
// null (plain least squares). Returns the number of residual blocks added.
// CHECK-fails on invalid options (programmer error; validate with Check()).
int AddAlignmentResiduals(const TrackingImage& image, const PinholeCamera& cam,
                          const std::vector<Eigen::Vector3d>& points_ref, const PoseParameterization& param,
                          const ceres::LossFunction* loss, const AlignmentCostOptions& options, double* x,
                          ceres::Problem* problem);

// Unweighted residuals (N) and the N x 6 Jacobian in the CANONICAL tangent at
// T_cur_ref (left perturbation, xi = [rho; phi]; no loss), for the degeneracy
// analyser and diagnostics. valid[i] = 0 for points outside the image/mask or
// behind the camera (their rows are zero, residual 255). Any output may be null.
void EvaluateAlignment(const TrackingImage& image, const PinholeCamera& cam,
                       const std::vector<Eigen::Vector3d>& points_ref, const SE3& T_cur_ref,
                       Eigen::VectorXd* residuals, Eigen::Matrix<double, Eigen::Dynamic, 6>* J_canonical,
                       std::vector<uint8_t>* valid);

// Robust cost sum_i 0.5 rho(r_i^2) at T_cur_ref (0.5 r^2 if loss is null),
// as ceres reports it for the problem built by AddAlignmentResiduals.
double AlignmentCost(const TrackingImage& image, const PinholeCamera& cam,
                     const std::vector<Eigen::Vector3d>& points_ref, const SE3& T_cur_ref,
                     const ceres::LossFunction* loss);

// The Gauss-Newton normal equations of the same problem, for solvers that do
// not go through Ceres (solvers/lean_solver.h). Residuals and dr/dp are the
// Ceres cost's (one implementation: PointResidual in alignment_cost.cc); the
// Jacobian row of a point is formed in the canonical tangent,
// J_can = [dr/dp, p x dr/dp], then mapped into the tangent of
// param.manifold() (the space Ceres' LM works in) by the fixed 6x6
// TangentFromCanonical(x): J_tan = J_can * M. The loss is applied per point
// exactly as Ceres' Corrector does (internal::CorrectResidual), so
// JtJ / Jtr / cost are what Ceres assembles for DENSE_NORMAL_CHOLESKY (up to
// summation order).
struct AlignmentNormalEquations {
  double cost = 0.0;                // sum_i 0.5 rho(r_i^2): Ceres' cost
  Matrix6d JtJ = Matrix6d::Zero();  // sum_i J_i^T J_i (corrected, tangent of the manifold), symmetric
  Vector6d Jtr = Vector6d::Zero();  // sum_i J_i^T r_i (corrected): the gradient
  int points_valid = 0;
  int points_inlier = -1;  // LinearizeOptions::inlier_residual >= 0 only
  // Only if canonical_batch_size > 0: UNWEIGHTED (no loss) J_can^T J_can
  // over consecutive batches of canonical_batch_size points in the given
  // order (the last batch may be partial): the degeneracy check's terms
  // (solvers/degeneracy.h, DegeneracyFromBatches) at the same evaluation.
  std::vector<Matrix6d> H_canonical_batches;
};

struct LinearizeOptions {
  bool normal = true;            // false: cost (and points_valid) only
  int canonical_batch_size = 0;  // > 0: also H_canonical_batches
  // ESVO's robust weighting (ESVO_NOTES.md) instead of Ceres' corrector: the
  // residual scaled by sqrt(rho'(r^2)), the Jacobian not. cost stays
  // sum_i 0.5 rho(r_i^2). Used by the esvo_batched scheme only.
  bool esvo_weighting = false;
  // >= 0: also count points_inlier (valid and |r| <= inlier_residual, raw r),
  // solvers/tracker.h's CountValidInliers at the same pose.
  double inlier_residual = -1.0;
};
// Points points_ref[0..n) at ambient x (layout of `param`). `loss` may be null.
void LinearizeAlignment(const TrackingImage& image, const PinholeCamera& cam,
                        const Eigen::Vector3d* points_ref, int n, const PoseParameterization& param,
                        const ceres::LossFunction* loss, const double* x, const LinearizeOptions& options,
                        AlignmentNormalEquations* out);

// Evaluates at ambient x (layout of `param`); normal = false computes the
// cost only. `loss` may be null.
void LinearizeAlignment(const TrackingImage& image, const PinholeCamera& cam,
                        const std::vector<Eigen::Vector3d>& points_ref, const PoseParameterization& param,
                        const ceres::LossFunction* loss, const double* x, bool normal,
                        int canonical_batch_size, AlignmentNormalEquations* out);

// M with J_tangent = J_canonical * M at x: tangent delta of param.manifold()
// moves the pose by the canonical xi = M delta (to first order), M =
// pinv(dx/dxi) * dPlus/ddelta.
Matrix6d TangentFromCanonical(const PoseParameterization& param, const double* x);

}  // namespace evtrack
