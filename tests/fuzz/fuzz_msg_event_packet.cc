// event_camera_msgs/EventPacket decoder, then its evt3 payload (twice, so the
// decoder's state carried over from packet to packet is exercised too).
#include "core/io/ros_msgs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  evtrack::EventPacketMsg pk;
  if (!evtrack::DecodeEventPacket(data, size, &pk).ok()) return 0;
  evtrack::Evt3Decoder dec;
  evtrack::EventStream out;
  for (int k = 0; k < 2; ++k)
    if (!dec.Decode(pk.events, pk.events_size, pk.is_bigendian, pk.width, pk.height, pk.header.stamp_ns, &out)
             .ok())
      break;
  return 0;
}
