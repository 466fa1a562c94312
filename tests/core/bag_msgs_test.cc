// Byte-level fixtures for each ROS message decoder (bytes written out by
// hand from the message definitions, independent of the library encoders),
// encoder round trips, and damaged messages.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "core/io/ros_msgs.h"

namespace evtrack {
namespace {

// Hand serialisation helpers (little endian).
struct Bytes {
  std::vector<uint8_t> b;
  Bytes& u8(uint8_t v) {
    b.push_back(v);
    return *this;
  }
  Bytes& u16(uint16_t v) { return u8(v & 0xff).u8(v >> 8); }
  Bytes& u32(uint32_t v) { return u16(v & 0xffff).u16(v >> 16); }
  Bytes& u64(uint64_t v) { return u32(static_cast<uint32_t>(v)).u32(static_cast<uint32_t>(v >> 32)); }
  Bytes& f64(double d) {
    uint64_t v;
    std::memcpy(&v, &d, 8);
    return u64(v);
  }
  Bytes& str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
    return *this;
  }
  Bytes& header(uint32_t seq, uint32_t sec, uint32_t nsec, const std::string& frame) {
    return u32(seq).u32(sec).u32(nsec).str(frame);
  }
};

TEST(BagMsgs, EventArrayFromHandWrittenBytes) {
  const std::vector<uint8_t> bytes = {
      0x07, 0x00, 0x00, 0x00,                          // header.seq = 7
      0x01, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00,  // header.stamp = 1 s + 2 ns
      0x02, 0x00, 0x00, 0x00, 'a',  'b',               // frame_id "ab"
      0xB4, 0x00, 0x00, 0x00,                          // height 180
      0xF0, 0x00, 0x00, 0x00,                          // width 240
      0x02, 0x00, 0x00, 0x00,                          // 2 events
      0xEF, 0x00, 0xB3, 0x00,                          // x 239, y 179
      0xD9, 0x3E, 0x8E, 0x57, 0xFF, 0xC9, 0x9A, 0x3B,  // ts 1468939993 s + 999999999 ns
      0x01,                                            // polarity true
      0x02, 0x01, 0x05, 0x00,                          // x 258, y 5
      0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,  // ts 1 ns
      0x00};                                           // polarity false
  EventStream ev;
  EventArrayInfo info;
  const Status s = DecodeEventArray(bytes.data(), bytes.size(), &ev, &info);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(info.header.seq, 7u);
  EXPECT_EQ(info.header.stamp_ns, 1000000002);
  EXPECT_EQ(info.header.frame_id, "ab");
  EXPECT_EQ(info.width, 240u);
  EXPECT_EQ(info.height, 180u);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].x, 239);
  EXPECT_EQ(ev[0].y, 179);
  EXPECT_EQ(ev[0].t_ns, 1468939993999999999LL);
  EXPECT_EQ(ev[0].polarity, 1);
  EXPECT_EQ(ev[1].x, 258);
  EXPECT_EQ(ev[1].y, 5);
  EXPECT_EQ(ev[1].t_ns, 1);
  EXPECT_EQ(ev[1].polarity, 0);

  // One byte short: the event count no longer matches the bytes left.
  EventStream ev2;
  const Status bad = DecodeEventArray(bytes.data(), bytes.size() - 1, &ev2);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("field 'events' at byte 30"), std::string::npos) << bad.message();
  EXPECT_EQ(ev2.size(), 0u);
  // Cut inside the frame_id string.
  EXPECT_NE(DecodeEventArray(bytes.data(), 15, &ev2).message().find("field 'header.frame_id' at byte 12"),
            std::string::npos);
}

TEST(BagMsgs, CameraInfoFromHandWrittenBytes) {
  Bytes m;
  m.header(3, 10, 20, "cam").u32(260).u32(346).str("equidistant").u32(4);
  const double D[4] = {-0.048, 0.0113, -0.0554, 0.0215};
  for (double d : D) m.f64(d);
  for (int i = 0; i < 9; ++i)
    m.f64(i == 0 ? 226.38 : i == 4 ? 226.15 : i == 2 ? 173.6 : i == 5 ? 133.7 : i == 8 ? 1 : 0);
  for (int i = 0; i < 9; ++i) m.f64(i % 4 == 0 ? 1.0 : 0.0);
  for (int i = 0; i < 12; ++i) m.f64(i == 0 || i == 5 ? 199.653 : i == 3 ? -19.94 : i == 10 ? 1 : 0);
  m.u32(0).u32(0).u32(0).u32(0).u32(0).u32(0).u8(0);
  CameraInfoMsg ci;
  const Status s = DecodeCameraInfo(m.b.data(), m.b.size(), &ci);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(ci.width, 346u);
  EXPECT_EQ(ci.height, 260u);
  EXPECT_EQ(ci.distortion_model, "equidistant");
  ASSERT_EQ(ci.D.size(), 4u);
  EXPECT_EQ(ci.D[2], -0.0554);
  EXPECT_EQ(ci.K[0], 226.38);
  EXPECT_EQ(ci.K[5], 133.7);
  EXPECT_EQ(ci.R[4], 1.0);
  EXPECT_EQ(ci.P[3], -19.94);
  EXPECT_EQ(ci.header.stamp_ns, 10000000020);
  // Round trip through the encoder gives the same bytes.
  std::vector<uint8_t> enc;
  EncodeCameraInfo(ci, &enc);
  EXPECT_EQ(enc, m.b);
  // Trailing garbage and a huge D count are errors, not crashes.
  Bytes extra = m;
  extra.u8(9);
  EXPECT_NE(DecodeCameraInfo(extra.b.data(), extra.b.size(), &ci).message().find("1 trailing bytes"),
            std::string::npos);
  Bytes huge;
  huge.header(0, 0, 0, "").u32(1).u32(1).str("plumb_bob").u32(0xffffffffu);
  EXPECT_FALSE(DecodeCameraInfo(huge.b.data(), huge.b.size(), &ci).ok());
}

TEST(BagMsgs, PoseStampedAndOdometryFromHandWrittenBytes) {
  Bytes p;
  p.header(1, 1500000000, 123456789, "world").f64(1.5).f64(-2.25).f64(0.125);
  p.f64(0.0).f64(0.0).f64(std::sqrt(0.5)).f64(std::sqrt(0.5));  // qx qy qz qw
  PoseMsg m;
  ASSERT_TRUE(DecodePoseStamped(p.b.data(), p.b.size(), &m).ok());
  EXPECT_EQ(m.header.stamp_ns, 1500000000123456789LL);
  EXPECT_EQ(m.position, Eigen::Vector3d(1.5, -2.25, 0.125));
  EXPECT_EQ(m.orientation.w(), std::sqrt(0.5));
  EXPECT_EQ(m.orientation.z(), std::sqrt(0.5));
  EXPECT_EQ(m.orientation.x(), 0.0);
  EXPECT_FALSE(DecodePoseStamped(p.b.data(), p.b.size() - 8, &m).ok());

  Bytes o;
  o.header(2, 7, 8, "odom").str("base_link").f64(4).f64(5).f64(6).f64(0).f64(1).f64(0).f64(0);
  for (int i = 0; i < 36 + 6 + 36; ++i) o.f64(0.5);
  PoseMsg od;
  const Status s = DecodeOdometry(o.b.data(), o.b.size(), &od);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(od.child_frame_id, "base_link");
  EXPECT_EQ(od.position, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(od.orientation.y(), 1.0);
  EXPECT_EQ(od.header.stamp_ns, 7000000008);
  const Status cut = DecodeOdometry(o.b.data(), o.b.size() - 1, &od);
  EXPECT_NE(cut.message().find("twist.covariance"), std::string::npos) << cut.message();
}

// EVT 3.0 words written by hand.
TEST(BagMsgs, Evt3PacketFromHandWrittenWords) {
  Bytes w;
  w.u16(0x2007);  // ADDR_X before any time: skipped
  w.u16(0x8001);  // TIME_HIGH 1
  w.u16(0x6002);  // TIME_LOW 2 -> t = 4098 us
  w.u16(0x0005);  // ADDR_Y 5
  w.u16(0x2803);  // ADDR_X x=3, polarity 1
  w.u16(0x300A);  // VECT_BASE_X x=10, polarity 0
  w.u16(0x4005);  // VECT_12 bits 0, 2 -> x 10, 12; base -> 22
  w.u16(0x5081);  // VECT_8 bits 0, 7 -> x 22, 29; base -> 30
  w.u16(0xA001);  // EXT_TRIGGER (skipped)
  w.u16(0xE000);  // OTHERS (skipped)
  w.u16(0x6003);  // TIME_LOW 3 -> t = 4099 us
  w.u16(0x00B3);  // ADDR_Y 179
  w.u16(0x2001);  // ADDR_X x=1, polarity 0
  w.u16(0x2FFF);  // ADDR_X x=2047 (outside 640 px): dropped
  w.u16(0x8FFF);  // TIME_HIGH 0xFFF
  w.u16(0x6FFF);  // TIME_LOW 0xFFF -> t = 2^24 - 1 us
  w.u16(0x2802);  // x=2, pol 1
  w.u16(0x8000);  // TIME_HIGH 0 < 0xFFF: rollover
  w.u16(0x6000);  // t = 2^24 us
  w.u16(0x2804);  // x=4, pol 1

  Bytes msg;
  msg.header(0, 5, 0, "evt")
      .u32(480)
      .u32(640)
      .u64(42)
      .u64(0)
      .str("evt3")
      .u8(0)
      .u32(static_cast<uint32_t>(w.b.size()));
  msg.b.insert(msg.b.end(), w.b.begin(), w.b.end());
  EventPacketMsg pk;
  const Status s = DecodeEventPacket(msg.b.data(), msg.b.size(), &pk);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(pk.encoding, "evt3");
  EXPECT_EQ(pk.width, 640u);
  EXPECT_EQ(pk.height, 480u);
  EXPECT_EQ(pk.seq, 42u);
  EXPECT_EQ(pk.events_size, w.b.size());

  Evt3Decoder dec;
  EventStream ev;
  ASSERT_TRUE(
      dec.Decode(pk.events, pk.events_size, pk.is_bigendian, pk.width, pk.height, pk.header.stamp_ns, &ev)
          .ok());
  // t_ns = 5 s (header stamp of the first packet) + (sensor_us - 4098) * 1000.
  const int64_t base = 5000000000LL;
  struct E {
    uint16_t x, y;
    int64_t t;
    uint8_t p;
  };
  const std::vector<E> want = {{3, 5, base, 1},
                               {10, 5, base, 0},
                               {12, 5, base, 0},
                               {22, 5, base, 0},
                               {29, 5, base, 0},
                               {1, 179, base + 1000, 0},
                               {2, 179, base + (16777215LL - 4098) * 1000, 1},
                               {4, 179, base + (16777216LL - 4098) * 1000, 1}};
  ASSERT_EQ(ev.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(ev[i].x, want[i].x) << i;
    EXPECT_EQ(ev[i].y, want[i].y) << i;
    EXPECT_EQ(ev[i].t_ns, want[i].t) << i;
    EXPECT_EQ(ev[i].polarity, want[i].p) << i;
  }
  EXPECT_EQ(dec.dropped(), 1u);
  EXPECT_EQ(dec.triggers(), 1u);

  // The same words big endian.
  std::vector<uint8_t> be = w.b;
  for (size_t i = 0; i + 1 < be.size(); i += 2) std::swap(be[i], be[i + 1]);
  Evt3Decoder dec_be;
  EventStream ev_be;
  ASSERT_TRUE(dec_be.Decode(be.data(), be.size(), true, 640, 480, base, &ev_be).ok());
  ASSERT_EQ(ev_be.size(), ev.size());
  for (size_t i = 0; i < ev.size(); ++i) EXPECT_EQ(ev_be[i].t_ns, ev[i].t_ns);

  // Odd byte count, unknown word type.
  EXPECT_FALSE(dec.Decode(w.b.data(), 3, false, 640, 480, 0, &ev).ok());
  Bytes bad;
  bad.u16(0x8000).u16(0x6000).u16(0xB123);
  const Status sb = Evt3Decoder().Decode(bad.b.data(), bad.b.size(), false, 640, 480, 0, &ev);
  EXPECT_NE(sb.message().find("unknown word type 0xB at byte 4"), std::string::npos) << sb.message();
}

TEST(BagMsgs, Evt3EncoderRoundTripIsExactAcrossPackets) {
  // Random sorted events at whole microseconds, with runs on one row that
  // the encoder packs into VECT_12 / VECT_8 words; 40 s so the 24-bit clock
  // rolls over twice.
  std::mt19937 rng(5);
  EventStream ev;
  const int64_t t0 = 1700000000000000000LL;
  int64_t t_us = 0;
  while (ev.size() < 20000) {
    t_us += rng() % 12000;
    const uint16_t y = rng() % 480;
    const uint8_t p = rng() & 1;
    uint16_t x = rng() % 600;
    const int run = 1 + rng() % 6;
    for (int k = 0; k < run; ++k) {
      ev.Append(x, y, t0 + t_us * 1000, p);
      x += 1 + rng() % 3;
    }
  }
  ASSERT_GT(t_us, 2 * (1LL << 24));
  Evt3Decoder dec;
  EventStream out;
  for (size_t i = 0; i < ev.size(); i += 1000) {
    std::vector<uint8_t> words;
    EncodeEvt3(ev.SliceIndex(i, i + 1000), t0, &words);
    EventPacketMsg pk;
    pk.header.stamp_ns = ev.t_ns()[i];
    pk.width = 640;
    pk.height = 480;
    pk.encoding = "evt3";
    std::vector<uint8_t> msg;
    EncodeEventPacket(pk, words, &msg);
    EventPacketMsg back;
    ASSERT_TRUE(DecodeEventPacket(msg.data(), msg.size(), &back).ok());
    ASSERT_TRUE(dec.Decode(back.events, back.events_size, false, 640, 480, back.header.stamp_ns, &out).ok());
  }
  ASSERT_EQ(out.size(), ev.size());
  for (size_t i = 0; i < ev.size(); ++i) {
    ASSERT_EQ(out[i].x, ev[i].x) << i;
    ASSERT_EQ(out[i].y, ev[i].y) << i;
    ASSERT_EQ(out[i].t_ns, ev[i].t_ns) << i;
    ASSERT_EQ(out[i].polarity, ev[i].polarity) << i;
  }
}

TEST(BagMsgs, EventArrayEncoderRoundTripAndRandomTruncations) {
  EventStream ev;
  for (int i = 0; i < 50; ++i) ev.Append(i, 2 * i, 1600000000000000000LL + 12345 * i, i % 2);
  RosHeader h;
  h.seq = 9;
  h.stamp_ns = 1600000000000000001LL;
  h.frame_id = "davis";
  std::vector<uint8_t> m;
  EncodeEventArray(h, 346, 260, ev.All(), &m);
  EventStream back;
  ASSERT_TRUE(DecodeEventArray(m.data(), m.size(), &back).ok());
  ASSERT_EQ(back.size(), ev.size());
  for (size_t i = 0; i < ev.size(); ++i) EXPECT_EQ(back.t_ns()[i], ev.t_ns()[i]);
  for (size_t n = 0; n < m.size(); ++n) {
    EventStream tmp;
    EXPECT_FALSE(DecodeEventArray(m.data(), n, &tmp).ok()) << n;
    EXPECT_EQ(tmp.size(), 0u);
  }
}

}  // namespace
}  // namespace evtrack
