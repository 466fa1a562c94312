// Dataset configs (configs/datasets/*.yaml): topics, calibration (inline or a
// file), ground-truth options, sensor size.
#include "core/io/dataset_config.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  const std::string path = fuzz::WriteFile("dataset.yaml", data, size);
  DatasetConfig c;
  if (!LoadDatasetConfig(path, &c).ok()) return 0;
  StereoRig rig;
  bool found = false;
  ConfigCalibration(c, &rig, &found);
  return 0;
}
