// ROS bag v2.0 reader: round trips with all three compressions, filters,
// the roslz4 frame layout, and damaged files (every error names the file and
// a byte offset; never a crash - the sanitizer build runs these suites).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/io/ros_msgs.h"
#include "core/io/rosbag.h"
#include "core/io/rosbag_writer.h"

namespace evtrack {
namespace {

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string n = std::string(info->test_suite_name()) + "_" + info->name() + "_" + name;
  for (char& c : n)
    if (c == '/') c = '_';
  return ::testing::TempDir() + n;
}

std::vector<uint8_t> ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}
void WriteAll(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}
size_t Find(const std::vector<uint8_t>& hay, const std::string& needle, size_t from = 0) {
  for (size_t i = from; i + needle.size() <= hay.size(); ++i)
    if (std::memcmp(hay.data() + i, needle.data(), needle.size()) == 0) return i;
  return std::string::npos;
}

// Deterministic events: epoch-scale stamps with odd nanoseconds (exactness).
EventStream MakeEvents(size_t n, int64_t t0_ns, uint32_t seed) {
  std::mt19937 rng(seed);
  EventStream ev;
  int64_t t = t0_ns;
  for (size_t i = 0; i < n; ++i) {
    t += 1 + rng() % 20011;
    ev.Append(static_cast<uint16_t>(rng() % 346), static_cast<uint16_t>(rng() % 260), t, rng() & 1);
  }
  return ev;
}

struct Fixture {
  EventStream left, right;
  std::vector<PoseMsg> poses;
  size_t left_msgs = 0, right_msgs = 0;
};

// Writes a bag with two event topics, a PoseStamped topic and an unknown type.
Fixture WriteFixtureBag(const std::string& path, const std::string& compression,
                        size_t chunk_threshold = 4096) {
  Fixture fx;
  const int64_t t0 = 1468939993067416123LL;
  fx.left = MakeEvents(3000, t0, 1);
  fx.right = MakeEvents(2000, t0 + 77, 2);
  BagWriter w;
  EXPECT_TRUE(w.Open(path, compression, chunk_threshold).ok());
  const uint32_t cl =
      w.AddConnection("/davis/left/events", "dvs_msgs/EventArray", "5e8beee5a6c107e504c2e78903c224b8");
  const uint32_t cr =
      w.AddConnection("/davis/right/events", "dvs_msgs/EventArray", "5e8beee5a6c107e504c2e78903c224b8");
  const uint32_t cp = w.AddConnection("/optitrack/davis_stereo", "geometry_msgs/PoseStamped");
  const uint32_t cs = w.AddConnection("/rosout_text", "std_msgs/String");
  size_t il = 0, ir = 0;
  for (int k = 0; il < fx.left.size() || ir < fx.right.size(); ++k) {
    const size_t nl = std::min<size_t>(fx.left.size() - il, 250 + 13 * k % 70);
    if (nl > 0) {
      std::vector<uint8_t> m;
      RosHeader h;
      h.seq = k;
      h.stamp_ns = fx.left.t_ns()[il];
      h.frame_id = "left";
      EncodeEventArray(h, 346, 260, fx.left.SliceIndex(il, il + nl), &m);
      EXPECT_TRUE(w.Write(cl, fx.left.t_ns()[il + nl - 1] + 1000, m).ok());
      il += nl;
      ++fx.left_msgs;
    }
    const size_t nr = std::min<size_t>(fx.right.size() - ir, 300);
    if (nr > 0) {
      std::vector<uint8_t> m;
      RosHeader h;
      h.stamp_ns = fx.right.t_ns()[ir];
      EncodeEventArray(h, 346, 260, fx.right.SliceIndex(ir, ir + nr), &m);
      EXPECT_TRUE(w.Write(cr, fx.right.t_ns()[ir + nr - 1] + 2000, m).ok());
      ir += nr;
      ++fx.right_msgs;
    }
    PoseMsg p;
    p.header.stamp_ns = t0 + k * 10000000LL + 7;
    p.position = Eigen::Vector3d(0.1 * k, -0.25, 1.0 + 1e-3 * k);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * k, Eigen::Vector3d::UnitZ()));
    std::vector<uint8_t> m;
    EncodePoseStamped(p, &m);
    EXPECT_TRUE(w.Write(cp, p.header.stamp_ns, m).ok());
    fx.poses.push_back(p);
    const std::vector<uint8_t> s = {5, 0, 0, 0, 'h', 'e', 'l', 'l', 'o'};
    EXPECT_TRUE(w.Write(cs, p.header.stamp_ns + 1, s).ok());
  }
  EXPECT_TRUE(w.Close().ok());
  return fx;
}

void ExpectSameEvents(const EventStream& a, const EventStream& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x()[i], b.x()[i]) << i;
    ASSERT_EQ(a.y()[i], b.y()[i]) << i;
    ASSERT_EQ(a.t_ns()[i], b.t_ns()[i]) << i;
    ASSERT_EQ(a.polarity()[i], b.polarity()[i]) << i;
  }
}

class BagRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(BagRoundTrip, EventsPosesAndCountsAreExact) {
  const std::string path = TempPath("rt.bag");
  const Fixture fx = WriteFixtureBag(path, GetParam());
  std::unique_ptr<BagReader> bag;
  const Status s = BagReader::Open(path, &bag);
  ASSERT_TRUE(s.ok()) << s.message();
  const BagIndex& idx = bag->index();
  ASSERT_EQ(idx.connections.size(), 4u);
  EXPECT_GT(idx.chunks.size(), 3u);  // small threshold: several chunks
  const auto left_conns = idx.ConnectionsOnTopic("/davis/left/events");
  ASSERT_EQ(left_conns.size(), 1u);
  EXPECT_EQ(left_conns[0]->type, "dvs_msgs/EventArray");
  EXPECT_EQ(left_conns[0]->md5sum, "5e8beee5a6c107e504c2e78903c224b8");
  EXPECT_EQ(idx.MessageCount(left_conns[0]->id), fx.left_msgs);
  EXPECT_EQ(idx.MessageCount(idx.ConnectionsOnTopic("/davis/right/events")[0]->id), fx.right_msgs);

  std::unique_ptr<BagCursor> cur;
  ASSERT_TRUE(bag->OpenCursor(BagFilter(), &cur).ok());
  EventStream left, right;
  std::vector<PoseMsg> poses;
  size_t unknown = 0;
  BagMessage m;
  int64_t last_t = INT64_MIN;
  while (cur->Next(&m)) {
    EXPECT_GE(m.t_ns, idx.t_begin_ns());
    EXPECT_LE(m.t_ns, idx.t_end_ns());
    last_t = std::max(last_t, m.t_ns);
    if (m.connection->topic == "/davis/left/events") {
      ASSERT_TRUE(DecodeEventArray(m.data, m.size, &left).ok());
    } else if (m.connection->topic == "/davis/right/events") {
      EventArrayInfo info;
      ASSERT_TRUE(DecodeEventArray(m.data, m.size, &right, &info).ok());
      EXPECT_EQ(info.width, 346u);
      EXPECT_EQ(info.height, 260u);
    } else if (m.connection->type == "geometry_msgs/PoseStamped") {
      PoseMsg p;
      ASSERT_TRUE(DecodePoseStamped(m.data, m.size, &p).ok());
      poses.push_back(p);
    } else {
      ++unknown;
      EXPECT_EQ(m.size, 9u);
    }
  }
  ASSERT_TRUE(cur->status().ok()) << cur->status().message();
  EXPECT_EQ(last_t, idx.t_end_ns());
  ExpectSameEvents(left, fx.left);
  ExpectSameEvents(right, fx.right);
  ASSERT_EQ(poses.size(), fx.poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].header.stamp_ns, fx.poses[i].header.stamp_ns);
    EXPECT_EQ(poses[i].position, fx.poses[i].position);
    EXPECT_EQ(poses[i].orientation.coeffs(), fx.poses[i].orientation.coeffs());
  }
  EXPECT_EQ(unknown, fx.poses.size());
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(Compressions, BagRoundTrip, ::testing::Values("none", "bz2", "lz4"));

TEST(BagReader, TopicAndTimeFilters) {
  const std::string path = TempPath("f.bag");
  const Fixture fx = WriteFixtureBag(path, "lz4");
  std::unique_ptr<BagReader> bag;
  ASSERT_TRUE(BagReader::Open(path, &bag).ok());
  BagFilter f;
  f.topics = {"/optitrack/davis_stereo"};
  f.t0_ns = fx.poses[3].header.stamp_ns;
  f.t1_ns = fx.poses[7].header.stamp_ns;  // exclusive
  std::unique_ptr<BagCursor> cur;
  ASSERT_TRUE(bag->OpenCursor(f, &cur).ok());
  BagMessage m;
  std::vector<int64_t> stamps;
  while (cur->Next(&m)) {
    EXPECT_EQ(m.connection->topic, "/optitrack/davis_stereo");
    stamps.push_back(m.t_ns);
  }
  ASSERT_TRUE(cur->status().ok());
  ASSERT_EQ(stamps.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(stamps[i], fx.poses[3 + i].header.stamp_ns);
  // A topic that is not in the bag gives nothing and no error.
  f.topics = {"/nope"};
  ASSERT_TRUE(bag->OpenCursor(f, &cur).ok());
  EXPECT_FALSE(cur->Next(&m));
  EXPECT_TRUE(cur->status().ok());
}

TEST(BagReader, Lz4ChunksUseTheRoslz4FrameLayout) {
  // roslz4 writes: magic 0x184D2204, FLG = version 1 | block independence |
  // content checksum (0x64), BD = block size id << 4, header checksum;
  // incompressible blocks stored raw with the size's high bit set.
  const std::string path = TempPath("l.bag");
  BagWriter w;
  ASSERT_TRUE(w.Open(path, "lz4").ok());
  const uint32_t c = w.AddConnection("/noise", "std_msgs/UInt8MultiArray");
  std::mt19937 rng(3);
  std::vector<uint8_t> noise(60000);
  for (auto& b : noise) b = static_cast<uint8_t>(rng());
  ASSERT_TRUE(w.Write(c, 1000000001, noise).ok());
  ASSERT_TRUE(w.Close().ok());
  const std::vector<uint8_t> bytes = ReadAll(path);
  const size_t at = Find(bytes, std::string("\x04\x22\x4d\x18", 4), 4096);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(bytes[at + 4], 0x64);
  // BD: block size id in bits 6..4 (liblz4 lowers it for small chunks; roslz4 uses 1 MB = 6).
  EXPECT_EQ(bytes[at + 5] & 0x8f, 0);
  EXPECT_GE(bytes[at + 5] >> 4, 4);
  EXPECT_NE(bytes[at + 10] & 0x80, 0) << "incompressible block should be stored raw";
  std::unique_ptr<BagReader> bag;
  ASSERT_TRUE(BagReader::Open(path, &bag).ok());
  std::unique_ptr<BagCursor> cur;
  ASSERT_TRUE(bag->OpenCursor(BagFilter(), &cur).ok());
  BagMessage m;
  ASSERT_TRUE(cur->Next(&m));
  EXPECT_EQ(m.t_ns, 1000000001);
  ASSERT_EQ(m.size, noise.size());
  EXPECT_EQ(std::memcmp(m.data, noise.data(), noise.size()), 0);
  EXPECT_FALSE(cur->Next(&m));
  EXPECT_TRUE(cur->status().ok());
}

// ------------------------------------------------------------- damaged input

Status ReadEverything(const std::string& path) {
  std::unique_ptr<BagReader> bag;
  EVTRACK_RETURN_IF_ERROR(BagReader::Open(path, &bag));
  std::unique_ptr<BagCursor> cur;
  EVTRACK_RETURN_IF_ERROR(bag->OpenCursor(BagFilter(), &cur));
  BagMessage m;
  EventStream ev;
  while (cur->Next(&m))
    if (m.connection->type == "dvs_msgs/EventArray") {
      const Status d = DecodeEventArray(m.data, m.size, &ev);
      if (!d.ok())
        return Status::Error(path + ": chunk at byte " + std::to_string(m.chunk_pos) + ", offset " +
                             std::to_string(m.offset_in_chunk) + ": " + d.message());
    }
  return cur->status();
}

TEST(BagDamaged, WrongMagic) {
  const std::string path = TempPath("m.bag");
  WriteFixtureBag(path, "none");
  std::vector<uint8_t> b = ReadAll(path);
  b[9] = '1';  // "#ROSBAG V1.0"
  WriteAll(path, b);
  Status s = ReadEverything(path);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ": byte 0: unsupported bag version"), std::string::npos) << s.message();
  b[0] = 'X';
  WriteAll(path, b);
  s = ReadEverything(path);
  EXPECT_NE(s.message().find(path + ": byte 0: wrong magic"), std::string::npos) << s.message();
  EXPECT_FALSE(LooksLikeBag(path));
}

TEST(BagDamaged, TruncatedFileNamesTheIndexOffset) {
  const std::string path = TempPath("t.bag");
  WriteFixtureBag(path, "lz4");
  std::vector<uint8_t> b = ReadAll(path);
  b.resize(b.size() - 10);
  WriteAll(path, b);
  const Status s = ReadEverything(path);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ": byte "), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("past the end of the file"), std::string::npos) << s.message();
  b.resize(20);
  WriteAll(path, b);
  EXPECT_NE(ReadEverything(path).message().find(path + ": byte 13: record header length"), std::string::npos);
  b.resize(15);
  WriteAll(path, b);
  EXPECT_NE(ReadEverything(path).message().find(path + ": byte 13: truncated file"), std::string::npos);
}

TEST(BagDamaged, UnindexedBagIsRefusedWithAHint) {
  const std::string path = TempPath("u.bag");
  WriteFixtureBag(path, "none");
  std::vector<uint8_t> b = ReadAll(path);
  const size_t at = Find(b, "index_pos=");
  ASSERT_NE(at, std::string::npos);
  std::memset(b.data() + at + 10, 0, 8);
  WriteAll(path, b);
  const Status s = ReadEverything(path);
  EXPECT_NE(s.message().find("rosbag reindex"), std::string::npos) << s.message();
}

TEST(BagDamaged, UnknownCompression) {
  const std::string path = TempPath("c.bag");
  WriteFixtureBag(path, "lz4");
  std::vector<uint8_t> b = ReadAll(path);
  const size_t at = Find(b, "compression=lz4");
  ASSERT_NE(at, std::string::npos);
  b[at + 12] = 'z';
  b[at + 13] = 's';
  b[at + 14] = 't';
  WriteAll(path, b);
  const Status s = ReadEverything(path);
  ASSERT_FALSE(s.ok());
  // The chunk record starts 4 (header length) + 4 (field length) bytes before the first field.
  EXPECT_NE(s.message().find(path + ": byte "), std::string::npos);
  EXPECT_NE(s.message().find("unknown chunk compression 'zst'"), std::string::npos) << s.message();
}

TEST(BagDamaged, ChunkThatDoesNotDecompress) {
  for (const std::string comp : {"lz4", "bz2"}) {
    const std::string path = TempPath(comp + ".bag");
    WriteFixtureBag(path, comp);
    std::vector<uint8_t> b = ReadAll(path);
    const size_t at = Find(b, "compression=" + comp);
    ASSERT_NE(at, std::string::npos);
    // Corrupt the compressed payload of the first chunk.
    const size_t data_start = at + 200;
    for (size_t i = data_start; i < data_start + 64; ++i) b[i] ^= 0x5a;
    WriteAll(path, b);
    const Status s = ReadEverything(path);
    ASSERT_FALSE(s.ok()) << comp;
    EXPECT_NE(s.message().find(path + ": byte "), std::string::npos) << s.message();
    EXPECT_TRUE(s.message().find("does not decompress") != std::string::npos ||
                s.message().find("decompressed to") != std::string::npos)
        << s.message();
  }
}

TEST(BagDamaged, LengthFieldPastTheEndInsideAChunk) {
  const std::string path = TempPath("l.bag");
  WriteFixtureBag(path, "none");
  std::vector<uint8_t> b = ReadAll(path);
  // First message record of the first chunk: its header holds "op=\x02".
  const size_t op = Find(b, std::string("op=\x02", 4), 4096 + 13);
  ASSERT_NE(op, std::string::npos);
  // The record's header length is 4 (field length) + 4 bytes before "op=".
  const size_t rec = op - 8;
  const uint32_t hlen = LoadU32(b.data() + rec);
  b[rec + 4 + hlen + 3] = 0x7f;  // data length -> ~2 GB
  WriteAll(path, b);
  const Status s = ReadEverything(path);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("record data length"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("points past the end of the chunk"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find(path + ": byte 4109: chunk, offset"), std::string::npos) << s.message();
}

TEST(BagDamaged, EveryTruncationAndRandomCorruptionFailsCleanly) {
  const std::string path = TempPath("fuzz.bag");
  WriteFixtureBag(path, "lz4", 2048);
  const std::vector<uint8_t> good = ReadAll(path);
  const std::string cut = TempPath("cut.bag");
  int failures = 0;
  for (size_t n = 0; n < good.size(); n += good.size() / 150) {
    WriteAll(cut, std::vector<uint8_t>(good.begin(), good.begin() + n));
    const Status s = ReadEverything(cut);
    if (!s.ok()) {
      ++failures;
      EXPECT_EQ(s.message().rfind(cut + ":", 0), 0u) << s.message();
    }
  }
  EXPECT_GT(failures, 0);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<uint8_t> b = good;
    for (int k = 0; k < 4; ++k) b[rng() % b.size()] = static_cast<uint8_t>(rng());
    WriteAll(cut, b);
    const Status s = ReadEverything(cut);  // must not crash; errors name the file
    if (!s.ok()) {
      EXPECT_EQ(s.message().rfind(cut + ":", 0), 0u) << s.message();
    }
  }
}

}  // namespace
}  // namespace evtrack
