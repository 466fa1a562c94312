// Event Camera Dataset calib.txt ("fx fy cx cy k1 k2 p1 p2 k3"), then the
// rectification computed from it.
#include "core/io/ecd.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  const std::string path = fuzz::WriteFile("calib.txt", data, size);
  StereoRig rig;
  rig.has_right = false;
  if (!ReadEcdCalib(path, 240, 180, &rig.left).ok()) return 0;
  rig.ComputeRectification();
  return 0;
}
