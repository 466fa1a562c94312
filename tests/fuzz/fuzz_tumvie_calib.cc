// TUM-VIE / Basalt camera-calibration JSON (event cameras 2 and 3 -> rig).
#include "core/io/event_h5_datasets.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  const std::string path = fuzz::WriteFile("camera-calibration.json", data, size);
  StereoRig rig;
  ReadTumvieCalibration(path, &rig);
  return 0;
}
