#pragma once
// Inverse-depth refinement of one event (ESVO's DepthProblemSolver), a lean
// one-parameter Levenberg-Marquardt on the DepthResidual cost (costs/), checked
// against Ceres' solver on the same cost in tests/solvers/mapping_test.cc.
//
// Minimises C(rho) = sum_i r_i(rho)^2 (r the Student-t weighted residuals):
// steps -g / (H (1 + lambda)) with g = J^T r, H = J^T J; a step that lowers C
// is taken and lambda /= 10, otherwise lambda = max(1, 4 lambda) (the step
// at least halves); stops after max_iterations evaluated steps, or after a
// step (taken or not) with |step| <= 1e-3 (|rho| + 1e-3) or |change of C| <=
// 1e-6 C. (ESVO's Eigen LM: xtol = ftol = 1e-6 on its trust region, 10
// iterations. 1e-3 of rho is 0.015 px of disparity at f b = 30 px, rho =
// 0.5, far below the culling std (0.015 1/m = 0.45 px), and the Student-t
// reweighting makes C noisier than tighter steps: with 1e-6 nearly every
// event spent all 10 iterations; 1e-3 takes ~2.5 and the simu_office_planar
// depth error of mapping_sim_test did not grow.) Variance of rho: stdvar^2 / H at the solution (ESVO:
// Tdist_stdvar^2 (J^T J)^-1).
#include "costs/depth_residual.h"

namespace evtrack {

struct RefinedDepth {
  double inv_depth = 0.0;  // 1/m, in the event's view
  double variance = 0.0;   // of inv_depth
  double cost = 0.0;       // C at the solution
  int iterations = 0;
};

// False if the warp is invalid at rho0 or at the solution, or J^T J is 0.
bool RefineInverseDepth(const DepthResidual& residual, double rho0, int max_iterations, double stdvar,
                        RefinedDepth* out);

}  // namespace evtrack
