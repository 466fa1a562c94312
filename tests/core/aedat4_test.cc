// AEDAT 4.0: hand-built FlatBuffers (IOHeader, EventPacket), LZ4 / zstd
// packets, stereo event streams plus IMU / trigger streams, damaged files.
#include "core/io/aedat4.h"

#include <gtest/gtest.h>
#include <lz4frame.h>
#include <zstd.h>

#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace evtrack {
namespace {

struct Buf {
  std::vector<uint8_t> b;
  void U16(uint16_t v) { Raw(&v, 2); }
  void U32(uint32_t v) { Raw(&v, 4); }
  void I64(int64_t v) { Raw(&v, 8); }
  void Raw(const void* p, size_t n) {
    b.insert(b.end(), static_cast<const uint8_t*>(p), static_cast<const uint8_t*>(p) + n);
  }
  void Pad(size_t align) {
    while (b.size() % align) b.push_back(0);
  }
};

struct Ev {
  int64_t t_us;
  int16_t x, y;
  bool on;
};

// Size-prefixed EventPacket: [size][root][EVTS][vtable 6 B + pad][table: soffset, uoffset][pad][count][16 B
// events].
std::vector<uint8_t> EventPacket(const std::vector<Ev>& ev) {
  Buf f;
  f.U32(16);         // root table at 16
  f.Raw("EVTS", 4);  // file identifier
  f.U16(6);          // vtable (at 8): its size,
  f.U16(8);          // the table's size,
  f.U16(4);          // field 0 (elements) at table + 4
  f.Pad(8);
  f.U32(8);                                 // table (at 16): soffset to the vtable = 16 - 8
  f.U32(8);                                 // field 0 at 20: vector at 20 + 8 = 28
  f.U32(0);                                 // pad to 28
  f.U32(static_cast<uint32_t>(ev.size()));  // vector length at 28, elements at 32 (8-aligned)
  for (const Ev& e : ev) {
    f.I64(e.t_us);
    f.Raw(&e.x, 2);
    f.Raw(&e.y, 2);
    const uint8_t on = e.on ? 1 : 0, pad[3] = {0, 0, 0};
    f.Raw(&on, 1);
    f.Raw(pad, 3);
  }
  Buf out;
  out.U32(static_cast<uint32_t>(f.b.size()));
  out.Raw(f.b.data(), f.b.size());
  return out.b;
}

// IOHeader table: compression (int32), dataTablePosition (int64), infoNode (string).
std::vector<uint8_t> IoHeader(int compression, int64_t data_table, const std::string& xml) {
  Buf f;
  f.U32(16);  // root table at 16
  f.U16(10);  // vtable at 4: size 10,
  f.U16(20);  // table size 20,
  f.U16(4);   // compression at table + 4,
  f.U16(8);   // dataTablePosition at table + 8,
  f.U16(16);  // infoNode at table + 16
  f.Pad(8);
  f.U32(12);  // table (at 16): soffset to the vtable = 16 - 4
  f.U32(static_cast<uint32_t>(compression));
  f.I64(data_table);
  f.U32(4);  // string at 32 + 4 = 36
  f.U32(static_cast<uint32_t>(xml.size()));
  f.Raw(xml.data(), xml.size());
  f.b.push_back(0);
  return f.b;
}

std::string Xml(bool stereo) {
  std::string x = "<dv version=\"2.0\"><node name=\"outInfo\" path=\"/mainloop/Recorder/outInfo/\">";
  auto stream = [&](int id, const char* type, const char* name, bool size) {
    x += "<node name=\"" + std::to_string(id) + "\" path=\"/mainloop/Recorder/outInfo/" + std::to_string(id) +
         "/\">";
    x += "<attr key=\"compression\" type=\"string\">LZ4</attr>";
    x += std::string("<attr key=\"originalOutputName\" type=\"string\">") + name + "</attr>";
    x += std::string("<attr key=\"typeIdentifier\" type=\"string\">") + type + "</attr>";
    if (size)
      x += "<node name=\"info\" path=\"/mainloop/Recorder/outInfo/" + std::to_string(id) +
           "/info/\"><attr key=\"sizeX\" type=\"int\">346</attr><attr key=\"sizeY\" type=\"int\">260</attr>"
           "<attr key=\"source\" type=\"string\">DAVIS346</attr></node>";
    x += "</node>";
  };
  stream(0, "EVTS", "events", true);
  stream(1, "IMUS", "imu", false);
  stream(2, "TRIG", "triggers", false);
  if (stereo) stream(3, "EVTS", "events_right", true);
  return x + "</node></dv>";
}

std::vector<uint8_t> Compress(int c, const std::vector<uint8_t>& in) {
  std::vector<uint8_t> out;
  if (c == 0) return in;
  if (c == 1) {
    out.resize(LZ4F_compressFrameBound(in.size(), nullptr));
    out.resize(LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), nullptr));
  } else {
    out.resize(ZSTD_compressBound(in.size()));
    out.resize(ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3));
  }
  return out;
}

struct Recording {
  std::vector<Ev> left, right;
};

std::string WriteFile(const std::string& name, int compression, const Recording& r, bool stereo,
                      std::vector<uint8_t>* bytes = nullptr) {
  Buf f;
  f.Raw("#!AER-DAT4.0\r\n", 14);
  const std::vector<uint8_t> io = IoHeader(compression, -1, Xml(stereo));
  f.U32(static_cast<uint32_t>(io.size()));
  f.Raw(io.data(), io.size());
  auto packet = [&](int32_t id, const std::vector<uint8_t>& body) {
    const std::vector<uint8_t> c = Compress(compression, body);
    f.Raw(&id, 4);
    f.U32(static_cast<uint32_t>(c.size()));
    f.Raw(c.data(), c.size());
  };
  for (size_t i = 0; i < r.left.size(); i += 250) {
    packet(0, EventPacket(
                  std::vector<Ev>(r.left.begin() + i, r.left.begin() + std::min(r.left.size(), i + 250))));
    packet(1, std::vector<uint8_t>(40, 7));  // an IMU packet (not decoded)
    if (stereo && i < r.right.size())
      packet(3, EventPacket(std::vector<Ev>(r.right.begin() + i,
                                            r.right.begin() + std::min(r.right.size(), i + 250))));
  }
  packet(2, std::vector<uint8_t>(24, 1));  // a trigger packet
  const std::string path = std::string(::testing::TempDir()) + "/evtrack_" + name;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(f.b.data()), static_cast<std::streamsize>(f.b.size()));
  if (bytes) *bytes = f.b;
  return path;
}

Recording MakeRecording() {
  std::mt19937 rng(4);
  Recording r;
  for (int s = 0; s < 2; ++s) {
    int64_t t = 1700000000000000LL + s;
    for (int i = 0; i < 1000; ++i) {
      t += rng() % 20;
      (s == 0 ? r.left : r.right)
          .push_back(
              {t, static_cast<int16_t>(rng() % 346), static_cast<int16_t>(rng() % 260), (rng() & 1) != 0});
    }
  }
  return r;
}

TEST(Aedat4, HandWrittenEventPacket) {
  const std::vector<uint8_t> p = EventPacket({{1000, 5, 6, true}, {1002, 345, 259, false}});
  EventStream s;
  ASSERT_TRUE(DecodeAedat4EventPacket(p.data(), p.size(), "pkt", &s).ok());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].t_ns, 1000000);
  EXPECT_EQ(s[0].x, 5);
  EXPECT_EQ(s[0].y, 6);
  EXPECT_EQ(s[0].polarity, 1);
  EXPECT_EQ(s[1].x, 345);
  EXPECT_EQ(s[1].polarity, 0);
  // Damaged: the count runs past the end; another identifier; a root past the end.
  std::vector<uint8_t> bad = p;
  bad[4 + 28] = 200;
  Status st = DecodeAedat4EventPacket(bad.data(), bad.size(), "pkt", &s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("200 events at byte 36 run past the end"), std::string::npos) << st.message();
  bad = p;
  std::memcpy(bad.data() + 8, "IMUS", 4);
  st = DecodeAedat4EventPacket(bad.data(), bad.size(), "pkt", &s);
  EXPECT_NE(st.message().find("not an EventPacket"), std::string::npos) << st.message();
  bad = p;
  bad[4] = 250;
  EXPECT_FALSE(DecodeAedat4EventPacket(bad.data(), bad.size(), "pkt", &s).ok());
  EXPECT_EQ(s.size(), 2u);  // nothing appended on error
}

TEST(Aedat4, StereoFileEveryCompression) {
  const Recording r = MakeRecording();
  for (int c : {0, 1, 3}) {
    SCOPED_TRACE(c);
    const std::string path = WriteFile("stereo" + std::to_string(c) + ".aedat4", c, r, true);
    std::unique_ptr<Sequence> seq;
    const Status s = OpenSequence(path, SequenceOpenOptions(), &seq);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(seq->format(), "aedat4");
    EXPECT_TRUE(seq->has_right());
    EXPECT_EQ(seq->rig().left.width, 346);
    EXPECT_EQ(seq->t_begin_ns(), r.left.front().t_us * 1000);
    EXPECT_EQ(seq->t_end_ns(), std::max(r.left.back().t_us, r.right.back().t_us) * 1000);
    const std::vector<TopicInfo> topics = seq->topics();
    ASSERT_EQ(topics.size(), 4u);
    EXPECT_EQ(topics[1].type, "IMUS");
    EXPECT_EQ(topics[1].messages, 4u);
    EXPECT_EQ(topics[2].type, "TRIG");
    EXPECT_EQ(topics[2].messages, 1u);
    for (int side = 0; side < 2; ++side) {
      std::unique_ptr<EventSource> src;
      ASSERT_TRUE(seq->OpenEvents(static_cast<CameraSide>(side), &src).ok());
      EventStream got;
      for (int64_t t = seq->t_begin_ns(); !src->Done(); t += 3000000)
        ASSERT_TRUE(src->ReadUntil(t, &got).ok());
      const std::vector<Ev>& want = side == 0 ? r.left : r.right;
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < want.size(); ++i) {
        ASSERT_EQ(got[i].t_ns, want[i].t_us * 1000) << i;
        ASSERT_EQ(got[i].x, want[i].x) << i;
        ASSERT_EQ(got[i].polarity, want[i].on ? 1 : 0) << i;
      }
    }
  }
}

TEST(Aedat4, DamagedFilesNameFileAndOffset) {
  const Recording r = MakeRecording();
  std::vector<uint8_t> bytes;
  WriteFile("ok.aedat4", 1, r, false, &bytes);
  const std::string path = std::string(::testing::TempDir()) + "/evtrack_bad.aedat4";
  auto write = [&](const std::vector<uint8_t>& b) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  };
  Aedat4Header h;
  // Truncated IO header.
  write(std::vector<uint8_t>(bytes.begin(), bytes.begin() + 40));
  Status s = ReadAedat4Header(path, &h);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ": IO header of"), std::string::npos) << s.message();
  // The last packet cut short: its size goes past the end.
  write(std::vector<uint8_t>(bytes.begin(), bytes.end() - 5));
  s = ReadAedat4Header(path, &h);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("goes past the end of the data"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("packet at byte "), std::string::npos) << s.message();
  // A stream the header does not name.
  std::vector<uint8_t> b = bytes;
  uint32_t io_len;
  std::memcpy(&io_len, b.data() + 14, 4);
  const size_t first_packet = 18 + io_len;
  b[first_packet] = 9;
  write(b);
  s = ReadAedat4Header(path, &h);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("packet at byte " + std::to_string(first_packet) + " belongs to stream 9"),
            std::string::npos)
      << s.message();
  // A damaged LZ4 frame inside the first event packet.
  b = bytes;
  for (size_t i = first_packet + 8 + 7; i < first_packet + 8 + 40; ++i) b[i] ^= 0x5A;
  write(b);
  std::unique_ptr<Sequence> seq;
  s = OpenSequence(path, SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ": packet at byte " + std::to_string(first_packet)), std::string::npos)
      << s.message();
  // Not an AEDAT4 file at all.
  write(std::vector<uint8_t>(100, 'x'));
  EXPECT_FALSE(IsAedat4File(path));
  EXPECT_FALSE(ReadAedat4Header(path, &h).ok());
}

TEST(Aedat4, WriterMatchesTheHandWrittenPacketAndReadsBack) {
  const std::vector<Ev> ev = {{1000, 5, 6, true}, {1002, 345, 259, false}, {1002, 0, 0, true}};
  EventStream s;
  for (const Ev& e : ev)
    s.Append(static_cast<uint16_t>(e.x), static_cast<uint16_t>(e.y), e.t_us * 1000, e.on);
  std::vector<uint8_t> bytes;
  EncodeAedat4EventPacket(s.All(), &bytes);
  EXPECT_EQ(bytes, EventPacket(ev));
  const Recording r = MakeRecording();
  EventStream left, right;
  for (const Ev& e : r.left)
    left.Append(static_cast<uint16_t>(e.x), static_cast<uint16_t>(e.y), e.t_us * 1000, e.on);
  for (const Ev& e : r.right)
    right.Append(static_cast<uint16_t>(e.x), static_cast<uint16_t>(e.y), e.t_us * 1000, e.on);
  const std::string path = std::string(::testing::TempDir()) + "/evtrack_writer.aedat4";
  ASSERT_TRUE(WriteAedat4Events(path, 3, left, &right, 346, 260, 128).ok());
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence(path, SequenceOpenOptions(), &seq).ok());
  ASSERT_TRUE(seq->has_right());
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kRight, &src).ok());
  EventStream got;
  ASSERT_TRUE(src->ReadUntil(INT64_MAX, &got).ok());
  ASSERT_EQ(got.size(), right.size());
  EXPECT_EQ(got.t_ns(), right.t_ns());
  EXPECT_EQ(got.x(), right.x());
}

}  // namespace
}  // namespace evtrack
