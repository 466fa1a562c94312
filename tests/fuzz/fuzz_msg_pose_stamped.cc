// geometry_msgs/PoseStamped decoder.
#include "core/io/ros_msgs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  evtrack::PoseMsg m;
  evtrack::DecodePoseStamped(data, size, &m);
  return 0;
}
