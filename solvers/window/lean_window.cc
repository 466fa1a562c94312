#include "solvers/window/lean_window.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace evtrack {

namespace {
// Ceres 2.1 defaults (Solver::Options), as solvers/lean_solver.cc.
constexpr double kMinRelativeDecrease = 1e-3;
constexpr double kMaxRadius = 1e16;
constexpr double kMinRadius = 1e-32;
constexpr double kMinDiagonal = 1e-6;
constexpr double kMaxDiagonal = 1e32;
constexpr int kMaxConsecutiveInvalidSteps = 5;

// The free blocks' ambient values, stacked.
struct Stacked {
  std::vector<int> free;  // block indices of the free blocks, in order
  int A = 0;
  Eigen::VectorXd Gather(const WindowProblem& p) const {
    Eigen::VectorXd v(A * static_cast<int>(free.size()));
    for (size_t k = 0; k < free.size(); ++k)
      v.segment(A * static_cast<int>(k), A) = Eigen::Map<const Eigen::VectorXd>(p.x[free[k]].data(), A);
    return v;
  }
  // Plus block by block: out = Plus(v, delta); false if a Plus fails.
  bool Plus(const WindowProblem& p, const Eigen::VectorXd& v, const Eigen::VectorXd& delta,
            Eigen::VectorXd* out) const {
    out->resize(v.size());
    for (size_t k = 0; k < free.size(); ++k) {
      const int o = A * static_cast<int>(k);
      if (!p.param->manifold()->Plus(v.data() + o, delta.data() + 6 * k, out->data() + o)) return false;
    }
    return true;
  }
  // Pointers per block: free blocks into v, constants into the problem.
  std::vector<const double*> Pointers(const WindowProblem& p, const Eigen::VectorXd& v) const {
    std::vector<const double*> xs(p.x.size());
    for (size_t i = 0; i < p.x.size(); ++i) xs[i] = p.x[i].data();
    for (size_t k = 0; k < free.size(); ++k) xs[free[k]] = v.data() + A * static_cast<int>(k);
    return xs;
  }
};

}  // namespace

bool SolveBandedSpd(const Eigen::MatrixXd& A, int bandwidth, const Eigen::VectorXd& b, Eigen::VectorXd* z) {
  const int n = static_cast<int>(A.rows());
  CHECK(A.cols() == n && b.size() == n && bandwidth >= 0);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);  // lower triangle, band only
  for (int j = 0; j < n; ++j) {
    const int lo = std::max(0, j - bandwidth);
    double d = A(j, j);
    for (int k = lo; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    L(j, j) = std::sqrt(d);
    const int hi = std::min(n - 1, j + bandwidth);
    for (int i = j + 1; i <= hi; ++i) {
      double s = A(i, j);
      for (int k = std::max(lo, i - bandwidth); k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / L(j, j);
    }
  }
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    double s = b[i];
    for (int k = std::max(0, i - bandwidth); k < i; ++k) s -= L(i, k) * y[k];
    y[i] = s / L(i, i);
  }
  z->resize(n);
  for (int i = n - 1; i >= 0; --i) {
    double s = y[i];
    for (int k = i + 1; k <= std::min(n - 1, i + bandwidth); ++k) s -= L(k, i) * (*z)[k];
    (*z)[i] = s / L(i, i);
  }
  return z->allFinite();
}

LeanSolverSummary SolveWindowLean(const LeanSolverOptions& options, WindowProblem* p) {
  Stacked st;
  st.A = p->param->ambient_size();
  for (int i = 0; i < p->num_blocks(); ++i)
    if (!p->constant[i]) st.free.push_back(i);
  const int n = 6 * static_cast<int>(st.free.size());
  const int band = 6 * (p->BlockBandwidth() + 1) - 1;  // scalar bandwidth of H
  LeanSolverSummary sum;
  Eigen::VectorXd x = st.Gather(*p), xc, xg;
  WindowProblem::Normal cur, cand;
  p->Linearize(st.Pointers(*p, x), true, &cur);
  sum.initial_cost = sum.final_cost = cur.cost;
  if (!cur.finite) {
    sum.termination = "FAILURE";
    sum.message = "Residual and Jacobian evaluation failed.";
    return sum;
  }
  if (n == 0) {
    sum.termination = "CONVERGENCE";
    sum.message = "No free parameter blocks.";
    return sum;
  }
  // Jacobi scaling, fixed at iteration 0.
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s[i] = 1.0 / (1.0 + std::sqrt(cur.H(i, i)));
  Eigen::MatrixXd Hs;
  Eigen::VectorXd gs;
  double gmax = 0.0;
  auto prepare = [&](const WindowProblem::Normal& ne) {
    Hs = s.asDiagonal() * ne.H * s.asDiagonal();
    gs = s.cwiseProduct(ne.g);
    st.Plus(*p, x, -ne.g, &xg);
    gmax = (x - xg).lpNorm<Eigen::Infinity>();
  };
  prepare(cur);
  double x_norm = x.norm();
  double radius = options.initial_trust_region_radius, decrease_factor = 2.0;
  bool successful = true;  // iteration 0 counts as successful
  int iteration = 0, invalid_in_row = 0;
  Eigen::VectorXd diagonal;
  bool reuse_diagonal = false;
  for (;;) {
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
    if (!reuse_diagonal) diagonal = Hs.diagonal().cwiseMax(kMinDiagonal).cwiseMin(kMaxDiagonal);
    reuse_diagonal = true;
    Eigen::MatrixXd Hd = Hs;
    Hd.diagonal() += diagonal / radius;
    Eigen::VectorXd z;
    const bool solved = SolveBandedSpd(Hd, band, -gs, &z);
    const double model_change = solved ? -(z.dot(gs) + 0.5 * z.dot(Hs * z)) : 0.0;
    if (!solved || !(model_change > 0.0)) {  // invalid step (or linear solver failure)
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
    const Eigen::VectorXd delta = s.cwiseProduct(z);
    double cand_cost = std::numeric_limits<double>::max();
    if (st.Plus(*p, x, delta, &xc)) {
      p->Linearize(st.Pointers(*p, xc), true, &cand);
      if (cand.finite) cand_cost = cand.cost;
    } else {
      xc = x;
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
  for (size_t k = 0; k < st.free.size(); ++k)
    Eigen::Map<Eigen::VectorXd>(p->x[st.free[k]].data(), st.A) = x.segment(st.A * static_cast<int>(k), st.A);
  sum.final_cost = cur.cost;
  return sum;
}

}  // namespace evtrack
