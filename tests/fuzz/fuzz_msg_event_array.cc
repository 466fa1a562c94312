// dvs_msgs/EventArray decoder.
#include "core/io/ros_msgs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  evtrack::EventStream out;
  evtrack::EventArrayInfo info;
  evtrack::DecodeEventArray(data, size, &out, &info);
  return 0;
}
