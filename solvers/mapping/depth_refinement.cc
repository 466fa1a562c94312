#include "solvers/mapping/depth_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace evtrack {

namespace {
constexpr double kXTol = 1e-3, kFTol = 1e-6;
}  // namespace

bool RefineInverseDepth(const DepthResidual& residual, double rho0, int max_iterations, double stdvar,
                        RefinedDepth* out) {
  const int n = residual.size();
  double rbuf[512], jbuf[512];
  std::vector<double> big;
  double *r = rbuf, *J = jbuf;
  if (n > 512) {
    big.resize(2 * n);
    r = big.data();
    J = big.data() + n;
  }
  auto eval = [&](double rho, double* C, double* g, double* H) {
    const bool ok = residual.Weighted(rho, r, J);
    double c = 0, gg = 0, hh = 0;
    for (int i = 0; i < n; ++i) {
      c += r[i] * r[i];
      gg += J[i] * r[i];
      hh += J[i] * J[i];
    }
    *C = c;
    *g = gg;
    *H = hh;
    return ok;
  };
  double rho = rho0, C, g, H;
  if (!eval(rho, &C, &g, &H) || !(H > 0.0)) return false;
  double lambda = 1e-4;
  int it = 0;
  for (; it < max_iterations; ++it) {
    const double step = -g / (H * (1.0 + lambda));
    const double rho_new = rho + step;
    double C_new, g_new, H_new;
    const bool ok = eval(rho_new, &C_new, &g_new, &H_new);
    const bool small_step = std::abs(step) <= kXTol * (std::abs(rho) + kXTol);
    const bool small_change = ok && std::abs(C - C_new) <= kFTol * C;
    if (ok && C_new < C && H_new > 0.0) {
      rho = rho_new;
      C = C_new;
      g = g_new;
      H = H_new;
      lambda = std::max(lambda / 10.0, 1e-12);
    } else {
      lambda = std::max(1.0, 4.0 * lambda);  // halves the step, then / 5, / 17, ...
    }
    if (small_step || small_change || lambda > 1e8) {
      ++it;
      break;
    }
  }
  // The Jacobian at the accepted rho is the last successful evaluation's H.
  out->inv_depth = rho;
  out->variance = stdvar * stdvar / H;
  out->cost = C;
  out->iterations = it;
  return true;
}

}  // namespace evtrack
