#include "costs/ceres_compat.h"

namespace evtrack {
std::string CeresVersionString() { return CERES_VERSION_STRING; }
}  // namespace evtrack
