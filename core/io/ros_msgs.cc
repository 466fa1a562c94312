#include "core/io/ros_msgs.h"

#include <cstring>

#include "core/io/rosbag.h"

namespace evtrack {

namespace {

// Bounded reader over one serialised message. The first failure is kept.
class MsgReader {
 public:
  MsgReader(const uint8_t* p, size_t n, const char* type) : p_(p), n_(n), type_(type) {}
  bool ok() const { return ok_; }
  size_t pos() const { return pos_; }
  size_t left() const { return n_ - pos_; }
  const uint8_t* here() const { return p_ + pos_; }

  bool Need(size_t k, const char* field) {
    if (!ok_) return false;
    if (k > n_ - pos_) {
      Fail(field, "needs " + std::to_string(k) + " bytes, only " + std::to_string(n_ - pos_) + " left of " +
                      std::to_string(n_));
      return false;
    }
    return true;
  }
  void Fail(const char* field, const std::string& why) {
    if (!ok_) return;
    ok_ = false;
    error_ = std::string(type_) + ": field '" + field + "' at byte " + std::to_string(pos_) + ": " + why;
  }
  uint8_t U8(const char* f) {
    if (!Need(1, f)) return 0;
    return p_[pos_++];
  }
  uint32_t U32(const char* f) {
    if (!Need(4, f)) return 0;
    const uint32_t v = LoadU32(p_ + pos_);
    pos_ += 4;
    return v;
  }
  uint64_t U64(const char* f) {
    if (!Need(8, f)) return 0;
    const uint64_t v = LoadU64(p_ + pos_);
    pos_ += 8;
    return v;
  }
  double F64(const char* f) {
    if (!Need(8, f)) return 0;
    double v;
    std::memcpy(&v, p_ + pos_, 8);
    pos_ += 8;
    return v;
  }
  int64_t Time(const char* f) {
    if (!Need(8, f)) return 0;
    const int64_t t = RosTimeToNs(LoadU32(p_ + pos_), LoadU32(p_ + pos_ + 4));
    pos_ += 8;
    return t;
  }
  std::string String(const char* f) {
    const uint32_t len = U32(f);
    if (!Need(len, f)) return {};
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  void Skip(size_t k, const char* f) {
    if (Need(k, f)) pos_ += k;
  }
  void Header(RosHeader* h) {
    h->seq = U32("header.seq");
    h->stamp_ns = Time("header.stamp");
    h->frame_id = String("header.frame_id");
  }
  void Pose(PoseMsg* m) {
    const double x = F64("pose.position.x"), y = F64("pose.position.y"), z = F64("pose.position.z");
    const double qx = F64("pose.orientation.x"), qy = F64("pose.orientation.y"),
                 qz = F64("pose.orientation.z"), qw = F64("pose.orientation.w");
    m->position = Eigen::Vector3d(x, y, z);
    m->orientation = Eigen::Quaterniond(qw, qx, qy, qz);
  }
  Status Finish() {
    if (ok_ && pos_ != n_) {
      error_ = std::string(type_) + ": " + std::to_string(n_ - pos_) +
               " trailing bytes after the last field (message is " + std::to_string(n_) + " bytes)";
      ok_ = false;
    }
    return ok_ ? Status::Ok() : Status::Error(error_);
  }
  Status Result() const { return ok_ ? Status::Ok() : Status::Error(error_); }

 private:
  const uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;
  const char* type_;
  bool ok_ = true;
  std::string error_;
};

void PutU16(std::vector<uint8_t>* o, uint16_t v) {
  o->push_back(static_cast<uint8_t>(v));
  o->push_back(static_cast<uint8_t>(v >> 8));
}
void PutU32(std::vector<uint8_t>* o, uint32_t v) {
  for (int i = 0; i < 4; ++i) o->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void PutU64(std::vector<uint8_t>* o, uint64_t v) {
  for (int i = 0; i < 8; ++i) o->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void PutF64(std::vector<uint8_t>* o, double v) {
  uint64_t u;
  std::memcpy(&u, &v, 8);
  PutU64(o, u);
}
void PutTime(std::vector<uint8_t>* o, int64_t t_ns) {
  PutU32(o, static_cast<uint32_t>(t_ns / 1000000000LL));
  PutU32(o, static_cast<uint32_t>(t_ns % 1000000000LL));
}
void PutString(std::vector<uint8_t>* o, const std::string& s) {
  PutU32(o, static_cast<uint32_t>(s.size()));
  o->insert(o->end(), s.begin(), s.end());
}
void PutPose(std::vector<uint8_t>* o, const PoseMsg& m) {
  for (int i = 0; i < 3; ++i) PutF64(o, m.position[i]);
  PutF64(o, m.orientation.x());
  PutF64(o, m.orientation.y());
  PutF64(o, m.orientation.z());
  PutF64(o, m.orientation.w());
}

}  // namespace

Status DecodeEventArray(const uint8_t* data, size_t size, EventStream* out, EventArrayInfo* info) {
  MsgReader r(data, size, "dvs_msgs/EventArray");
  EventArrayInfo local;
  EventArrayInfo* inf = info ? info : &local;
  r.Header(&inf->header);
  inf->height = r.U32("height");
  inf->width = r.U32("width");
  const uint32_t n = r.U32("events (count)");
  if (!r.ok()) return r.Result();
  if (static_cast<uint64_t>(n) * 13 != r.left())
    return Status::Error("dvs_msgs/EventArray: field 'events' at byte " + std::to_string(r.pos()) + ": " +
                         std::to_string(n) + " events need " + std::to_string(static_cast<uint64_t>(n) * 13) +
                         " bytes, the message has " + std::to_string(r.left()) + " left");
  inf->count = n;
  const uint8_t* p = r.here();
  for (uint32_t i = 0; i < n; ++i, p += 13) {
    const uint16_t x = static_cast<uint16_t>(p[0] | (p[1] << 8));
    const uint16_t y = static_cast<uint16_t>(p[2] | (p[3] << 8));
    out->Append(x, y, RosTimeToNs(LoadU32(p + 4), LoadU32(p + 8)), p[12] ? 1 : 0);
  }
  return Status::Ok();
}

Status DecodeCameraInfo(const uint8_t* data, size_t size, CameraInfoMsg* m) {
  MsgReader r(data, size, "sensor_msgs/CameraInfo");
  r.Header(&m->header);
  m->height = r.U32("height");
  m->width = r.U32("width");
  m->distortion_model = r.String("distortion_model");
  const uint32_t nd = r.U32("D (count)");
  if (r.ok() && static_cast<uint64_t>(nd) * 8 > r.left())
    r.Fail("D", std::to_string(nd) + " coefficients do not fit");
  m->D.clear();
  for (uint32_t i = 0; r.ok() && i < nd; ++i) m->D.push_back(r.F64("D"));
  for (double& v : m->K) v = r.F64("K");
  for (double& v : m->R) v = r.F64("R");
  for (double& v : m->P) v = r.F64("P");
  r.U32("binning_x");
  r.U32("binning_y");
  r.Skip(4 * 4 + 1, "roi");
  return r.Finish();
}

Status DecodePoseStamped(const uint8_t* data, size_t size, PoseMsg* m) {
  MsgReader r(data, size, "geometry_msgs/PoseStamped");
  r.Header(&m->header);
  r.Pose(m);
  return r.Finish();
}

Status DecodeOdometry(const uint8_t* data, size_t size, PoseMsg* m) {
  MsgReader r(data, size, "nav_msgs/Odometry");
  r.Header(&m->header);
  m->child_frame_id = r.String("child_frame_id");
  r.Pose(m);
  r.Skip(36 * 8, "pose.covariance");
  r.Skip(6 * 8, "twist.twist");
  r.Skip(36 * 8, "twist.covariance");
  return r.Finish();
}

Status DecodeEventPacket(const uint8_t* data, size_t size, EventPacketMsg* m) {
  MsgReader r(data, size, "event_camera_msgs/EventPacket");
  r.Header(&m->header);
  m->height = r.U32("height");
  m->width = r.U32("width");
  m->seq = r.U64("seq");
  m->time_base = r.U64("time_base");
  m->encoding = r.String("encoding");
  m->is_bigendian = r.U8("is_bigendian") != 0;
  const uint32_t n = r.U32("events (count)");
  if (!r.Need(n, "events")) return r.Result();
  m->events = r.here();
  m->events_size = n;
  m->events_offset = r.pos();
  r.Skip(n, "events");
  return r.Finish();
}

Status Evt3Decoder::Decode(const uint8_t* bytes, size_t size, bool big_endian, uint32_t width,
                           uint32_t height, int64_t header_stamp_ns, EventStream* out) {
  if (size % 2 != 0)
    return Status::Error("evt3: " + std::to_string(size) + " bytes is not a whole number of 16-bit words");
  const size_t nw = size / 2;
  for (size_t i = 0; i < nw; ++i) {
    const uint16_t w = big_endian ? static_cast<uint16_t>((bytes[2 * i] << 8) | bytes[2 * i + 1])
                                  : static_cast<uint16_t>(bytes[2 * i] | (bytes[2 * i + 1] << 8));
    const unsigned code = w >> 12;
    switch (code) {
      case 0x8: {  // TIME_HIGH
        const uint64_t t = w & 0xFFF;
        const uint64_t last = (time_high_ >> 12) & 0xFFF;
        if (has_high_ && t < last && last - t > 10) time_high_ += (1ULL << 24);
        time_high_ = (time_high_ & ~((1ULL << 24) - 1)) | (t << 12);
        has_high_ = true;
        break;
      }
      case 0x6:  // TIME_LOW
        time_low_ = w & 0xFFF;
        if (has_high_ && !has_time_) {
          has_time_ = true;
          if (!has_offset_) {
            offset_ns_ = header_stamp_ns - static_cast<int64_t>(time_high_ | time_low_) * 1000;
            has_offset_ = true;
          }
        }
        break;
      case 0x0:
        y_ = w & 0x7FF;
        break;
      case 0x2: {
        if (!has_time_) break;
        const uint16_t x = w & 0x7FF;
        if (x < width && y_ < height)
          out->Append(x, y_, static_cast<int64_t>(time_high_ | time_low_) * 1000 + offset_ns_, (w >> 11) & 1);
        else
          ++dropped_;
        break;
      }
      case 0x3:
        base_x_ = w & 0x7FF;
        vect_pol_ = (w >> 11) & 1;
        break;
      case 0x4:
      case 0x5: {
        const int bits = code == 0x4 ? 12 : 8;
        if (has_time_) {
          const int64_t t = static_cast<int64_t>(time_high_ | time_low_) * 1000 + offset_ns_;
          for (int b = 0; b < bits; ++b) {
            if (!(w & (1u << b))) continue;
            const unsigned x = base_x_ + b;
            if (x < width && y_ < height)
              out->Append(static_cast<uint16_t>(x), y_, t, vect_pol_);
            else
              ++dropped_;
          }
        }
        base_x_ = static_cast<uint16_t>(base_x_ + bits);
        break;
      }
      case 0xA:
        ++triggers_;
        break;
      case 0x7:
      case 0x9:
      case 0xE:
      case 0xF:
        break;
      default:
        return Status::Error("evt3: unknown word type 0x" + std::string(1, "0123456789ABCDEF"[code]) +
                             " at byte " + std::to_string(2 * i));
    }
  }
  return Status::Ok();
}

// ---------------------------------------------------------------- encoders

void EncodeRosHeader(const RosHeader& h, std::vector<uint8_t>* o) {
  PutU32(o, h.seq);
  PutTime(o, h.stamp_ns);
  PutString(o, h.frame_id);
}

void EncodeEventArray(const RosHeader& h, uint32_t width, uint32_t height, const EventView& ev,
                      std::vector<uint8_t>* o) {
  EncodeRosHeader(h, o);
  PutU32(o, height);
  PutU32(o, width);
  PutU32(o, static_cast<uint32_t>(ev.size));
  o->reserve(o->size() + 13 * ev.size);
  for (size_t i = 0; i < ev.size; ++i) {
    PutU16(o, ev.x[i]);
    PutU16(o, ev.y[i]);
    PutTime(o, ev.t_ns[i]);
    o->push_back(ev.polarity[i] ? 1 : 0);
  }
}

void EncodeCameraInfo(const CameraInfoMsg& m, std::vector<uint8_t>* o) {
  EncodeRosHeader(m.header, o);
  PutU32(o, m.height);
  PutU32(o, m.width);
  PutString(o, m.distortion_model);
  PutU32(o, static_cast<uint32_t>(m.D.size()));
  for (double v : m.D) PutF64(o, v);
  for (double v : m.K) PutF64(o, v);
  for (double v : m.R) PutF64(o, v);
  for (double v : m.P) PutF64(o, v);
  PutU32(o, 0);
  PutU32(o, 0);
  for (int i = 0; i < 4; ++i) PutU32(o, 0);
  o->push_back(0);
}

void EncodePoseStamped(const PoseMsg& m, std::vector<uint8_t>* o) {
  EncodeRosHeader(m.header, o);
  PutPose(o, m);
}

void EncodeOdometry(const PoseMsg& m, std::vector<uint8_t>* o) {
  EncodeRosHeader(m.header, o);
  PutString(o, m.child_frame_id);
  PutPose(o, m);
  for (int i = 0; i < 36 + 6 + 36; ++i) PutF64(o, 0.0);
}

void EncodeEventPacket(const EventPacketMsg& m, const std::vector<uint8_t>& events, std::vector<uint8_t>* o) {
  EncodeRosHeader(m.header, o);
  PutU32(o, m.height);
  PutU32(o, m.width);
  PutU64(o, m.seq);
  PutU64(o, m.time_base);
  PutString(o, m.encoding);
  o->push_back(m.is_bigendian ? 1 : 0);
  PutU32(o, static_cast<uint32_t>(events.size()));
  o->insert(o->end(), events.begin(), events.end());
}

void EncodeEvt3(const EventView& ev, int64_t t_base_ns, std::vector<uint8_t>* o) {
  bool first = true;
  uint64_t last_high = 0, last_low = 0;
  int last_y = -1;
  size_t i = 0;
  while (i < ev.size) {
    const uint64_t t_us = static_cast<uint64_t>((ev.t_ns[i] - t_base_ns) / 1000);
    const uint64_t high = (t_us >> 12) & 0xFFF, low = t_us & 0xFFF;
    if (first || high != last_high) PutU16(o, static_cast<uint16_t>(0x8000 | high));
    if (first || high != last_high || low != last_low) PutU16(o, static_cast<uint16_t>(0x6000 | low));
    first = false;
    last_high = high;
    last_low = low;
    if (ev.y[i] != last_y) {
      PutU16(o, static_cast<uint16_t>(0x0000 | (ev.y[i] & 0x7FF)));
      last_y = ev.y[i];
    }
    // A run: same time, row and polarity, strictly increasing x within 12 of the base.
    size_t j = i + 1;
    while (j < ev.size && ev.t_ns[j] == ev.t_ns[i] && ev.y[j] == ev.y[i] &&
           ev.polarity[j] == ev.polarity[i] && ev.x[j] > ev.x[j - 1] && ev.x[j] - ev.x[i] < 12)
      ++j;
    if (j - i >= 2) {
      PutU16(o, static_cast<uint16_t>(0x3000 | (ev.polarity[i] ? 0x800 : 0) | (ev.x[i] & 0x7FF)));
      uint16_t mask = 0;
      for (size_t k = i; k < j; ++k) mask |= static_cast<uint16_t>(1u << (ev.x[k] - ev.x[i]));
      if (mask < 0x100)
        PutU16(o, static_cast<uint16_t>(0x5000 | mask));
      else
        PutU16(o, static_cast<uint16_t>(0x4000 | mask));
      i = j;
    } else {
      PutU16(o, static_cast<uint16_t>(0x2000 | (ev.polarity[i] ? 0x800 : 0) | (ev.x[i] & 0x7FF)));
      ++i;
    }
  }
}

}  // namespace evtrack
