#pragma once
// The one place that knows which Ceres version we build against (STYLE.md 7:
// 2.2 removed LocalParameterization; manifolds exist from 2.1).
#include <string>

#include <ceres/version.h>

#if CERES_VERSION_MAJOR < 2 || (CERES_VERSION_MAJOR == 2 && CERES_VERSION_MINOR < 1)
#error "evtrack needs Ceres >= 2.1 (ceres::Manifold)"
#endif

namespace evtrack {
std::string CeresVersionString();
}  // namespace evtrack
