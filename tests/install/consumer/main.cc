// A researcher's own project using an installed evtrack (find_package(evtrack)).
#include <cstdio>

#include "core/geometry.h"
#include "core/time.h"

int main() {
  const evtrack::SE3 T = evtrack::SE3::Exp(evtrack::Vector6d::Constant(0.1));
  std::printf("%s %.6f\n", evtrack::FormatSec9(1500000000).c_str(), T.Log().norm());
  return T.Log().isApprox(evtrack::Vector6d::Constant(0.1), 1e-12) ? 0 : 1;
}
