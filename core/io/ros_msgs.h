#pragma once
// Decoders (and, for fixtures, encoders) of the ROS1 serialised messages the
// event-camera datasets use, from the raw bytes of a bag message. No ROS.
//
// ROS1 serialisation: little endian, no padding; string = u32 length +
// bytes; T[] = u32 count + elements; T[N] = N elements; bool = 1 byte;
// time = u32 sec + u32 nsec (converted to int64 ns exactly).
//
//   std_msgs/Header            u32 seq, time stamp, string frame_id
//   dvs_msgs/EventArray        Header, u32 height, u32 width, Event[] events
//   dvs_msgs/Event             u16 x, u16 y, time ts, bool polarity (13 bytes)
//   sensor_msgs/CameraInfo     Header, u32 height, u32 width, string distortion_model,
//                              f64[] D, f64[9] K, f64[9] R, f64[12] P, u32 binning_x,
//                              u32 binning_y, RegionOfInterest (4 x u32, bool)
//   geometry_msgs/PoseStamped  Header, Pose (f64 x y z, f64 qx qy qz qw)
//   nav_msgs/Odometry          Header, string child_frame_id, Pose, f64[36] covariance,
//                              Twist (2 x 3 f64), f64[36] covariance
//   event_camera_msgs/EventPacket  Header, u32 height, u32 width, u64 seq,
//                              u64 time_base, string encoding, bool is_bigendian, u8[] events
//
// Every decoder checks each length against the message size; errors say
// which field at which byte offset of the message (callers prefix the file
// and the message's place in it).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/events.h"
#include "core/status.h"

namespace evtrack {

struct RosHeader {
  uint32_t seq = 0;
  int64_t stamp_ns = 0;
  std::string frame_id;
};

struct EventArrayInfo {
  RosHeader header;
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t count = 0;  // events in the message
};

// Appends the message's events to *out (x, y as stored, t = ts exactly,
// polarity 1 for true). No per-event allocation.
Status DecodeEventArray(const uint8_t* data, size_t size, EventStream* out, EventArrayInfo* info = nullptr);

struct CameraInfoMsg {
  RosHeader header;
  uint32_t width = 0, height = 0;
  std::string distortion_model;
  std::vector<double> D;
  std::array<double, 9> K{}, R{};
  std::array<double, 12> P{};
};
Status DecodeCameraInfo(const uint8_t* data, size_t size, CameraInfoMsg* msg);

struct PoseMsg {
  RosHeader header;
  std::string child_frame_id;  // Odometry only
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // as stored (x, y, z, w on the wire)
};
Status DecodePoseStamped(const uint8_t* data, size_t size, PoseMsg* msg);
Status DecodeOdometry(const uint8_t* data, size_t size, PoseMsg* msg);

struct EventPacketMsg {
  RosHeader header;
  uint32_t width = 0, height = 0;
  uint64_t seq = 0;
  uint64_t time_base = 0;
  std::string encoding;
  bool is_bigendian = false;
  const uint8_t* events = nullptr;  // points into the decoded message bytes
  size_t events_size = 0;
  size_t events_offset = 0;  // byte offset of events[0] in the message
};
Status DecodeEventPacket(const uint8_t* data, size_t size, EventPacketMsg* msg);

// Prophesee EVT 3.0 decoder (16-bit words, type in bits 15..12):
//   0x0 EVT_ADDR_Y   y = bits 10..0 (bit 11: system type)
//   0x2 EVT_ADDR_X   one event at x = bits 10..0, polarity = bit 11, current y and time
//   0x3 VECT_BASE_X  base x = bits 10..0, vector polarity = bit 11
//   0x4 VECT_12      events at base x + i for each set bit i of bits 11..0; base x += 12
//   0x5 VECT_8       events at base x + i for each set bit i of bits 7..0; base x += 8
//   0x6 EVT_TIME_LOW  lower 12 bits of the 24-bit microsecond time
//   0x8 EVT_TIME_HIGH upper 12 bits; a decrease (by more than 10 steps, as
//                     event_camera_codecs does) counts a 2^24 us rollover
//   0xA EXT_TRIGGER, 0xE OTHERS, 0x7/0xF CONTINUED, 0x9 padding: skipped
// Words before the first TIME_HIGH + TIME_LOW pair are skipped; events outside
// width x height are dropped (counted in dropped()). The state (time, y, base
// x) carries over from packet to packet of one stream, so use one decoder per
// topic.
//
// Time: the packet's time_base is undefined for evt3 (event_camera_msgs), so
// event times are the sensor clock mapped once onto the ROS clock:
//   t_ns = sensor_us * 1000 + offset_ns, offset_ns = header.stamp of the first
// packet with a valid time - 1000 * the first valid sensor time in it.
// Relative times are therefore exact sensor microseconds.
class Evt3Decoder {
 public:
  // Appends events of one packet to *out. Errors name the byte offset in the
  // packet's event bytes.
  Status Decode(const uint8_t* bytes, size_t size, bool big_endian, uint32_t width, uint32_t height,
                int64_t header_stamp_ns, EventStream* out);
  uint64_t dropped() const { return dropped_; }
  uint64_t triggers() const { return triggers_; }

 private:
  bool has_high_ = false, has_time_ = false, has_offset_ = false;
  uint64_t time_high_ = 0;  // (rollovers << 24) | (high << 12)
  uint16_t time_low_ = 0;
  uint16_t y_ = 0, base_x_ = 0;
  uint8_t vect_pol_ = 0;
  int64_t offset_ns_ = 0;
  uint64_t dropped_ = 0, triggers_ = 0;
};

// ---- Encoders (fixtures, benchmarks, and writing bags for ROS tools).
void EncodeRosHeader(const RosHeader& h, std::vector<uint8_t>* out);
void EncodeEventArray(const RosHeader& h, uint32_t width, uint32_t height, const EventView& events,
                      std::vector<uint8_t>* out);
void EncodeCameraInfo(const CameraInfoMsg& m, std::vector<uint8_t>* out);
void EncodePoseStamped(const PoseMsg& m, std::vector<uint8_t>* out);
void EncodeOdometry(const PoseMsg& m, std::vector<uint8_t>* out);
void EncodeEventPacket(const EventPacketMsg& m, const std::vector<uint8_t>& events,
                       std::vector<uint8_t>* out);
// EVT 3.0 words (little endian) for time-sorted events with t in whole
// microseconds of the sensor clock t_us = (t_ns - t_base_ns) / 1000; emits
// TIME_HIGH/TIME_LOW on change, ADDR_Y on change, and VECT_BASE_X + VECT_12 /
// VECT_8 for runs of same-time, same-row, same-polarity events, ADDR_X otherwise.
void EncodeEvt3(const EventView& events, int64_t t_base_ns, std::vector<uint8_t>* out);

}  // namespace evtrack
