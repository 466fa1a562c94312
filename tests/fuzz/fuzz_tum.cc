// TUM trajectories ("t tx ty tz qx qy qz qw"), strict and unsorted-tolerant.
#include "core/io/tum.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  const std::string path = fuzz::WriteFile("traj.txt", data, size);
  Trajectory t;
  const bool unsorted = size > 0 && (data[size - 1] & 1);
  if (!ReadTum(path, &t, unsorted).ok() || t.empty()) return 0;
  t.DurationSec();
  t.PathLengthM();
  return 0;
}
