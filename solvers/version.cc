#include "solvers/version.h"

#include <Eigen/Core>

#include "costs/ceres_compat.h"

namespace evtrack {
std::string VersionSummary() {
  return "evtrack 0.1.0, Ceres " + CeresVersionString() + ", Eigen " + std::to_string(EIGEN_WORLD_VERSION) +
         "." + std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION);
}
}  // namespace evtrack
