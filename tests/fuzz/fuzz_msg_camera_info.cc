// sensor_msgs/CameraInfo decoder.
#include "core/io/ros_msgs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  evtrack::CameraInfoMsg m;
  evtrack::DecodeCameraInfo(data, size, &m);
  return 0;
}
