// TUM-VIE events (events/{x,y,p,t} + ms_to_idx, no t_offset), as the file
// ..._events_left.h5 with a valid Basalt calibration next to it: opening,
// then every event like `evtrack info`.
#include "core/io/event_h5_datasets.h"
#include "tests/fuzz/fuzz_h5.h"
#include "tests/fuzz/fuzz_util.h"

namespace {
const char kCalibration[] = R"({"value0": {
  "T_imu_cam": [{"px": 0, "py": 0, "pz": 0, "qx": 0, "qy": 0, "qz": 0, "qw": 1},
                {"px": 0.1, "py": 0, "pz": 0, "qx": 0, "qy": 0, "qz": 0, "qw": 1},
                {"px": 0.02, "py": 0.01, "pz": 0, "qx": 0, "qy": 0, "qz": 0, "qw": 1},
                {"px": 0.13, "py": 0.01, "pz": 0, "qx": 0, "qy": 0, "qz": 0, "qw": 1}],
  "intrinsics": [
    {"camera_type": "kb4", "intrinsics": {"fx": 750, "fy": 750, "cx": 512, "cy": 512, "k1": 0, "k2": 0, "k3": 0, "k4": 0}},
    {"camera_type": "kb4", "intrinsics": {"fx": 750, "fy": 750, "cx": 512, "cy": 512, "k1": 0, "k2": 0, "k3": 0, "k4": 0}},
    {"camera_type": "kb4", "intrinsics": {"fx": 1050.5, "fy": 1049.9, "cx": 640.2, "cy": 362.1,
      "k1": -0.048, "k2": 0.019, "k3": -0.027, "k4": 0.017}},
    {"camera_type": "kb4", "intrinsics": {"fx": 1052.1, "fy": 1051.3, "cx": 635.7, "cy": 359.2,
      "k1": -0.046, "k2": 0.015, "k3": -0.022, "k4": 0.013}}],
  "resolution": [[1024, 1024], [1024, 1024], [1280, 720], [1280, 720]]}})";

void Run(const uint8_t* data, size_t size) {
  using namespace evtrack;
  static const std::string calib =
      fuzz::WriteFile("tumvie/camera-calibration.json", reinterpret_cast<const uint8_t*>(kCalibration),
                      sizeof(kCalibration) - 1);
  const std::string path = fuzz::WriteFile("tumvie/seq-events_left.h5", data, size);
  std::unique_ptr<Sequence> seq;
  if (!OpenTumvieSequence(path, DatasetConfig(), &seq).ok()) return;
  std::unique_ptr<EventSource> src;
  if (seq->OpenEvents(CameraSide::kLeft, &src).ok()) fuzz::DrainEvents(src.get(), seq->t_begin_ns());
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Run(data, size);
  evtrack::fuzz::CheckHdf5AllClosed();
  return 0;
}
