#pragma once
// The one place that knows which Ceres version we build against (STYLE.md 7:
// 2.2 removed LocalParameterization; manifolds exist from 2.1).
#include <ceres/version.h>

#include <string>

#if CERES_VERSION_MAJOR < 2 || (CERES_VERSION_MAJOR == 2 && CERES_VERSION_MINOR < 1)
#error "evtrack needs Ceres >= 2.1 (ceres::Manifold)"
#endif

// Behaviour of Ceres internals the costs rely on (checked by
// tests/costs/alignment_cost_test.cc, BlocksWithPerPointLossEqualOneBlockPerPoint):
//  * ResidualBlock::Evaluate calls a block's LossFunction right after its
//    CostFunction, on the squared norm of the residuals it just returned
//    (costs/alignment_cost.cc, PassThroughLoss; it CHECKs the squared norm).
//  * The per-point loss inside blocks reproduces internal/ceres/corrector.cc.

namespace evtrack {
std::string CeresVersionString();
}  // namespace evtrack
