#include "costs/marginal_prior.h"

#include <ceres/crs_matrix.h>
#include <glog/logging.h>

#include <Eigen/Dense>

#include "costs/alignment_cost.h"
#include "costs/pose_factors.h"

namespace evtrack {

using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace {

// Pseudo-inverse of a symmetric positive semi-definite matrix.
Eigen::MatrixXd PseudoInverseSpd(const Eigen::MatrixXd& A, double rel_tol) {
  if (A.size() == 0) return A;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (A + A.transpose()));
  const Eigen::VectorXd& s = es.eigenvalues();
  const double cut = rel_tol * std::max(s.maxCoeff(), 0.0);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(s.size());
  for (int i = 0; i < s.size(); ++i)
    if (s[i] > cut && s[i] > 0.0) inv[i] = 1.0 / s[i];
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

void SchurComplement(const Eigen::MatrixXd& H, const Eigen::VectorXd& b, int m, Eigen::MatrixXd* H_keep,
                     Eigen::VectorXd* b_keep, double rel_tol) {
  const int n = static_cast<int>(H.rows());
  CHECK(H.cols() == n && b.size() == n && m >= 0 && m <= n);
  const int k = n - m;
  const Eigen::MatrixXd Hmm_inv = PseudoInverseSpd(H.topLeftCorner(m, m), rel_tol);
  const Eigen::MatrixXd Hrm = H.bottomLeftCorner(k, m);
  *H_keep = H.bottomRightCorner(k, k) - Hrm * Hmm_inv * Hrm.transpose();
  *H_keep = 0.5 * (*H_keep + H_keep->transpose());
  *b_keep = b.tail(k) - Hrm * Hmm_inv * b.head(m);
}

void SqrtFromInformation(const Eigen::MatrixXd& H, const Eigen::VectorXd& b, Eigen::MatrixXd* R,
                         Eigen::VectorXd* e0, double rel_tol) {
  if (H.size() == 0) {  // nothing kept
    R->resize(0, H.cols());
    e0->resize(0);
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (H + H.transpose()));
  const Eigen::VectorXd& s = es.eigenvalues();
  const double cut = rel_tol * std::max(s.size() > 0 ? s.maxCoeff() : 0.0, 0.0);
  std::vector<int> keep;
  for (int i = 0; i < s.size(); ++i)
    if (s[i] > cut && s[i] > 0.0) keep.push_back(i);
  R->resize(static_cast<int>(keep.size()), H.cols());
  e0->resize(static_cast<int>(keep.size()));
  for (size_t j = 0; j < keep.size(); ++j) {
    const double sq = std::sqrt(s[keep[j]]);
    const Eigen::VectorXd u = es.eigenvectors().col(keep[j]);
    R->row(static_cast<int>(j)) = sq * u.transpose();
    (*e0)[static_cast<int>(j)] = u.dot(b) / sq;
  }
}

LinearPrior MarginalizeBlocks(ceres::Problem* problem,
                              const std::vector<ceres::ResidualBlockId>& residual_blocks,
                              const std::vector<double*>& block_ptrs,
                              const std::vector<PriorBlock>& blocks_in, int n_marg) {
  CHECK_EQ(block_ptrs.size(), blocks_in.size());
  CHECK(n_marg >= 0 && n_marg <= static_cast<int>(blocks_in.size()));
  std::vector<PriorBlock> blocks = blocks_in;
  int n_tan = 0;
  std::vector<int> offset;
  for (size_t i = 0; i < blocks.size(); ++i) {
    PriorBlock& pb = blocks[i];
    if (pb.param) {
      pb.size = pb.param->ambient_size();
      pb.T_bar = pb.param->ToPose(block_ptrs[i]);
    } else {
      pb.x_bar = Eigen::Map<const Eigen::VectorXd>(block_ptrs[i], pb.size);
    }
    CHECK_EQ(problem->ParameterBlockTangentSize(block_ptrs[i]), pb.tangent_size());
    offset.push_back(n_tan);
    n_tan += pb.tangent_size();
  }
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = block_ptrs;
  eo.residual_blocks = residual_blocks;
  eo.apply_loss_function = true;
  eo.num_threads = 1;
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  CHECK(problem->Evaluate(eo, &cost, &residuals, nullptr, &crs)) << "marginalisation: evaluation failed";
  CHECK_EQ(crs.num_cols, n_tan);
  // Dense Jacobian in the manifolds' tangents, then in the errors delta.
  RowMatX J = RowMatX::Zero(crs.num_rows, n_tan);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  for (size_t i = 0; i < blocks.size(); ++i) {
    if (!blocks[i].param) continue;
    // J_tan = J_can M  =>  J_can = J_tan M^-1 (at the linearisation point delta = 0).
    const Matrix6d M = TangentFromCanonical(*blocks[i].param, block_ptrs[i]);
    J.middleCols(offset[i], 6) = J.middleCols(offset[i], 6) * M.inverse();
  }
  const Eigen::Map<const Eigen::VectorXd> r(residuals.data(), static_cast<int>(residuals.size()));
  return MarginalizeInformation(J.transpose() * J, J.transpose() * r, blocks, n_marg);
}

LinearPrior MarginalizeInformation(const Eigen::MatrixXd& H, const Eigen::VectorXd& b,
                                   const std::vector<PriorBlock>& blocks, int n_marg) {
  CHECK(n_marg >= 0 && n_marg <= static_cast<int>(blocks.size()));
  int n = 0, m = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    n += blocks[i].tangent_size();
    if (static_cast<int>(i) < n_marg) m = n;
  }
  CHECK(H.rows() == n && H.cols() == n && b.size() == n);
  Eigen::MatrixXd H_keep;
  Eigen::VectorXd b_keep;
  SchurComplement(H, b, m, &H_keep, &b_keep);
  LinearPrior prior;
  prior.blocks.assign(blocks.begin() + n_marg, blocks.end());
  for (PriorBlock& pb : prior.blocks)
    if (pb.param) pb.size = pb.param->ambient_size();
  SqrtFromInformation(H_keep, b_keep, &prior.R, &prior.e0);
  return prior;
}

MarginalPriorCost::MarginalPriorCost(LinearPrior prior) : prior_(std::move(prior)) {
  int n = 0;
  for (PriorBlock& b : prior_.blocks) {
    if (b.param) b.size = b.param->ambient_size();
    mutable_parameter_block_sizes()->push_back(b.ambient_size());
    n += b.tangent_size();
  }
  CHECK_EQ(prior_.R.cols(), n);
  CHECK_EQ(prior_.e0.size(), prior_.R.rows());
  set_num_residuals(prior_.rows());
}

bool MarginalPriorCost::Evaluate(double const* const* x, double* residuals, double** jacobians) const {
  const int rows = prior_.rows();
  Eigen::Map<Eigen::VectorXd> r(residuals, rows);
  r = prior_.e0;
  int off = 0;
  bool finite = true;
  for (size_t i = 0; i < prior_.blocks.size(); ++i) {
    const PriorBlock& b = prior_.blocks[i];
    const int n = b.tangent_size();
    const auto Ri = prior_.R.middleCols(off, n);
    if (b.param) {
      const Vector6d d = (b.param->ToPose(x[i]) * b.T_bar.inverse()).Log();
      finite = finite && d.allFinite();
      r += Ri * d;
      if (jacobians && jacobians[i]) {
        const RowMatX Jc = Ri * LeftJacobianInvSE3(d);
        AmbientFromCanonical(*b.param, x[i], Jc.data(), rows, jacobians[i]);
      }
    } else {
      r += Ri * (Eigen::Map<const Eigen::VectorXd>(x[i], n) - b.x_bar);
      if (jacobians && jacobians[i]) Eigen::Map<RowMatX>(jacobians[i], rows, n) = Ri;
    }
    off += n;
  }
  return finite && r.allFinite();
}

}  // namespace evtrack
