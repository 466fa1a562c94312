#pragma once
// Marginalisation for windowed estimators: the Schur complement of the
// blocks leaving a window into a linear Gaussian prior on the blocks they
// were connected to, and that prior as a Ceres cost function (Ceres has none
// built in).
//
// Errors: each block of a prior has a linearisation point fixed when the
// prior is made, and an error delta that is 0 there:
//  * a pose block (PoseParameterization, ambient layout of the param, holding
//    T_cam_anchor): delta = Log(T T_bar^-1), the CANONICAL tangent
//    (core/geometry.h: left perturbation, [rho; phi]), so the prior does not
//    depend on the manifold or on the anchor the poses are expressed in;
//  * a Euclidean block of n doubles: delta = x - x_bar.
// The prior is linear in delta (first-estimate linearisation points; its
// Jacobian is R J_l^-1(delta) for poses, the exact derivative of the
// residual below), with the information and gradient at the time of
// marginalisation:
//   cost 0.5 |R delta + e0|^2 = 0.5 delta^T H delta + b^T delta + const,
//   R^T R = H, R^T e0 = b (directions with eigenvalue <= rel_tol * max
//   eigenvalue dropped: H may be rank deficient).
// After the window moves the estimate on, the remaining blocks' errors are
// non-zero and the prior pulls them back along H; a block stays in the
// next prior with its first linearisation point only if it is re-linearised
// there (MarginalizeBlocks evaluates every residual, prior included, at the
// current values: the documented choice; evtrack's alignment residuals make
// every pose observable, so there is no gauge direction the re-linearised
// prior could make spuriously observable).
#include <ceres/cost_function.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <vector>

#include "core/geometry.h"
#include "costs/pose_parameterization.h"

namespace evtrack {

// One parameter block of a prior: a pose block (param != null) or a
// Euclidean block of `size` doubles.
struct PriorBlock {
  const PoseParameterization* param = nullptr;  // must outlive the cost
  int size = 0;                                 // Euclidean: doubles; pose: set from param
  SE3 T_bar;                                    // pose linearisation point
  Eigen::VectorXd x_bar;                        // Euclidean linearisation point
  int tangent_size() const { return param ? 6 : size; }
  int ambient_size() const { return param ? param->ambient_size() : size; }
};

// The linear prior 0.5 |R delta + e0|^2 on `blocks` (delta stacked in order).
struct LinearPrior {
  std::vector<PriorBlock> blocks;
  Eigen::MatrixXd R;  // rows x sum of tangent sizes
  Eigen::VectorXd e0;
  int rows() const { return static_cast<int>(R.rows()); }
};

// Schur complement: eliminates the first m of the n dimensions of the
// Gaussian with information H and gradient b (cost 0.5 d^T H d + b^T d):
// H_keep = H_rr - H_rm H_mm^-1 H_mr, b_keep = b_r - H_rm H_mm^-1 b_m (H_mm
// through a pseudo-inverse, eigenvalues <= rel_tol * max dropped).
void SchurComplement(const Eigen::MatrixXd& H, const Eigen::VectorXd& b, int m, Eigen::MatrixXd* H_keep,
                     Eigen::VectorXd* b_keep, double rel_tol = 1e-12);

// R, e0 with R^T R = H and R^T e0 = b (on the kept eigen-directions).
void SqrtFromInformation(const Eigen::MatrixXd& H, const Eigen::VectorXd& b, Eigen::MatrixXd* R,
                         Eigen::VectorXd* e0, double rel_tol = 1e-12);

// Linearises `residual_blocks` of `problem` (loss applied, as the solver
// sees them) at the blocks' current values in the error delta of each block
// of `blocks` (linearisation points = current values; marginalised blocks
// first, then the kept ones), then eliminates the first `n_marg` blocks. The
// result is the prior on blocks[n_marg..] (x_bar / T_bar = their current
// values). `block_ptrs` are the parameter blocks (problem's pointers) in the
// same order; every block a residual block touches must be listed.
LinearPrior MarginalizeBlocks(ceres::Problem* problem,
                              const std::vector<ceres::ResidualBlockId>& residual_blocks,
                              const std::vector<double*>& block_ptrs, const std::vector<PriorBlock>& blocks,
                              int n_marg);

// The same from the Gauss-Newton normal equations H, b (cost 0.5 d^T H d +
// b^T d) already in the errors delta of `blocks` (canonical tangent for
// poses) at their linearisation points (blocks[i].T_bar / x_bar set):
// eliminates the first n_marg blocks. MarginalizeBlocks forms H, b from a
// Ceres problem and calls this; a solver that assembles its own normal
// equations (solvers/window) calls it directly.
LinearPrior MarginalizeInformation(const Eigen::MatrixXd& H, const Eigen::VectorXd& b,
                                   const std::vector<PriorBlock>& blocks, int n_marg);

// The prior as a cost on its blocks (parameter blocks in the order of
// prior.blocks, ambient layouts).
class MarginalPriorCost final : public ceres::CostFunction {
 public:
  explicit MarginalPriorCost(LinearPrior prior);
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override;
  const LinearPrior& prior() const { return prior_; }

 private:
  LinearPrior prior_;
};

}  // namespace evtrack
