// Raw evt3 words (the payload of an EventPacket) with a 640 x 480 sensor.
#include "core/io/ros_msgs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  evtrack::Evt3Decoder dec;
  evtrack::EventStream out;
  const bool big_endian = size > 0 && (data[0] & 1);
  dec.Decode(data, size, big_endian, 640, 480, 1000000000LL, &out);
  return 0;
}
