// Calibration YAML: Kalibr camchain, DSEC cam_to_cam, ESVO/ROS camera files,
// the project's calib.yaml (format detected from the keys, as `--calib` does).
#include "core/io/calib_readers.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  // ESVO pairs: the right file is the left one's name with "left" -> "right".
  const std::string path = fuzz::WriteFile("left.yaml", data, size);
  fuzz::WriteFile("right.yaml", data, size);
  StereoRig rig;
  ReadCalibrationFile(path, "", &rig);
  return 0;
}
