// nav_msgs/Odometry decoder.
#include "core/io/ros_msgs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  evtrack::PoseMsg m;
  evtrack::DecodeOdometry(data, size, &m);
  return 0;
}
