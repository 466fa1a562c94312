#include "solvers/window/window_problem.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "costs/alignment_cost.h"

namespace evtrack {

using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

int WindowProblem::AddBlock(const SE3& T) {
  CHECK(param != nullptr);
  x.emplace_back(param->ambient_size());
  param->FromPose(T, x.back().data());
  constant.push_back(false);
  return num_blocks() - 1;
}

std::vector<int> WindowProblem::FreeIndex(int* num_free) const {
  std::vector<int> idx(x.size(), -1);
  int n = 0;
  for (size_t i = 0; i < x.size(); ++i)
    if (!constant[i]) idx[i] = n++;
  if (num_free) *num_free = n;
  return idx;
}

int WindowProblem::BlockBandwidth() const {
  const std::vector<int> idx = FreeIndex(nullptr);
  int bw = 0;
  for (const Factor& f : factors)
    for (int a : f.blocks)
      for (int b : f.blocks)
        if (idx[a] >= 0 && idx[b] >= 0) bw = std::max(bw, std::abs(idx[a] - idx[b]));
  return bw;
}

void WindowProblem::AddToCeres(ceres::Problem* problem) {
  for (size_t i = 0; i < x.size(); ++i) {
    problem->AddParameterBlock(x[i].data(), param->ambient_size(), param->manifold());
    if (constant[i]) problem->SetParameterBlockConstant(x[i].data());
  }
  AlignmentCostOptions co;
  co.points_per_block = points_per_block;
  co.autodiff = autodiff;
  for (const Alignment& a : alignments)
    AddAlignmentResiduals(*a.image, *cam, *a.points, *param, loss, co, x[a.block].data(), problem);
  for (Factor& f : factors) {
    std::vector<double*> ptrs;
    for (int b : f.blocks) ptrs.push_back(x[b].data());
    problem->AddResidualBlock(f.cost.release(), nullptr, ptrs);
  }
  factors.clear();
}

void WindowProblem::Linearize(const std::vector<const double*>& xs, bool normal, Normal* out) const {
  CHECK_EQ(xs.size(), x.size());
  int nf = 0;
  const std::vector<int> idx = FreeIndex(&nf);
  out->cost = 0.0;
  out->finite = true;
  if (normal) {
    out->H.setZero(6 * nf, 6 * nf);
    out->g.setZero(6 * nf);
  }
  LinearizeOptions lo;
  lo.normal = normal;
  AlignmentNormalEquations ne;
  for (const Alignment& a : alignments) {
    LinearizeAlignment(*a.image, *cam, a.points->data(), static_cast<int>(a.points->size()), *param, loss,
                       xs[a.block], lo, &ne);
    out->cost += ne.cost;
    const int i = idx[a.block];
    if (normal && i >= 0) {
      out->H.block<6, 6>(6 * i, 6 * i) += ne.JtJ;
      out->g.segment<6>(6 * i) += ne.Jtr;
    }
  }
  const int A = param->ambient_size();
  RowMatX plus_jac(A, 6);
  for (const Factor& f : factors) {
    const ceres::CostFunction& c = *f.cost;
    const int rows = c.num_residuals();
    const int nb = static_cast<int>(f.blocks.size());
    Eigen::VectorXd r(rows);
    std::vector<RowMatX> J_amb(nb, RowMatX(rows, A));
    std::vector<double*> jac(nb, nullptr);
    std::vector<const double*> params(nb);
    for (int k = 0; k < nb; ++k) {
      params[k] = xs[f.blocks[k]];
      if (normal && idx[f.blocks[k]] >= 0) jac[k] = J_amb[k].data();
    }
    if (!c.Evaluate(params.data(), r.data(), normal ? jac.data() : nullptr) || !r.allFinite()) {
      out->finite = false;
      out->cost = std::numeric_limits<double>::infinity();
      return;
    }
    out->cost += 0.5 * r.squaredNorm();
    if (!normal) continue;
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6>> J(nb);
    for (int k = 0; k < nb; ++k) {
      if (jac[k] == nullptr) continue;
      param->manifold()->PlusJacobian(params[k], plus_jac.data());
      J[k] = J_amb[k] * plus_jac;  // rows x 6: the tangent Jacobian Ceres forms
    }
    for (int a = 0; a < nb; ++a) {
      if (jac[a] == nullptr) continue;
      const int i = idx[f.blocks[a]];
      out->g.segment<6>(6 * i) += J[a].transpose() * r;
      for (int b = 0; b < nb; ++b) {
        if (jac[b] == nullptr) continue;
        const int j = idx[f.blocks[b]];
        out->H.block<6, 6>(6 * i, 6 * j) += J[a].transpose() * J[b];
      }
    }
  }
  if (normal) out->finite = out->H.allFinite() && out->g.allFinite();
  out->finite = out->finite && std::isfinite(out->cost);
}

}  // namespace evtrack
