#pragma once
// Versions of evtrack and its numerical dependencies, for run.json.
#include <string>

namespace evtrack {
std::string VersionSummary();  // "evtrack 0.1.0, Ceres 2.1.0, Eigen 3.4.0"
}  // namespace evtrack
