// VECtor's bags: prophesee_event_msgs/EventArray (dvs_msgs' layout and md5)
// read like dvs_msgs; another md5 is refused naming the message.
#include <gtest/gtest.h>

#include <random>

#include "core/io/dataset_config.h"
#include "core/io/ros_msgs.h"
#include "core/io/rosbag_writer.h"
#include "core/io/sequence.h"

namespace evtrack {
namespace {

constexpr char kMd5[] = "5e8beee5a6c107e504c2e78903c224b8";

std::string WriteVectorBag(const std::string& name, const std::string& md5, EventStream* left,
                           EventStream* right) {
  const std::string path = std::string(::testing::TempDir()) + "/evtrack_" + name;
  std::mt19937 rng(5);
  for (int s = 0; s < 2; ++s) {
    EventStream& ev = s == 0 ? *left : *right;
    int64_t t = 1600000000000000000LL;
    for (int i = 0; i < 3000; ++i) {
      t += 1000 * (1 + rng() % 50);
      ev.Append(static_cast<uint16_t>(rng() % 640), static_cast<uint16_t>(rng() % 480), t, rng() & 1);
    }
  }
  BagWriter w;
  EXPECT_TRUE(w.Open(path).ok());
  const uint32_t c[2] = {w.AddConnection("/prophesee/left/events", "prophesee_event_msgs/EventArray", md5),
                         w.AddConnection("/prophesee/right/events", "prophesee_event_msgs/EventArray", md5)};
  std::vector<uint8_t> m;
  for (int s = 0; s < 2; ++s) {
    const EventStream& ev = s == 0 ? *left : *right;
    for (size_t i = 0; i < ev.size(); i += 300) {
      m.clear();
      RosHeader h;
      h.stamp_ns = ev.t_ns()[i];
      EncodeEventArray(h, 640, 480, ev.SliceIndex(i, std::min(ev.size(), i + 300)), &m);
      EXPECT_TRUE(w.Write(c[s], h.stamp_ns, m).ok());
    }
  }
  EXPECT_TRUE(w.Close().ok());
  return path;
}

TEST(VectorBag, PropheseeEventArraysReadAsStereo) {
  EventStream left, right;
  const std::string path = WriteVectorBag("vector.bag", kMd5, &left, &right);
  std::unique_ptr<Sequence> seq;
  const Status s = OpenSequence(path, SequenceOpenOptions(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(seq->has_right());
  EXPECT_EQ(seq->rig().left.width, 640);
  for (int side = 0; side < 2; ++side) {
    std::unique_ptr<EventSource> src;
    ASSERT_TRUE(seq->OpenEvents(static_cast<CameraSide>(side), &src).ok());
    EventStream got;
    ASSERT_TRUE(src->ReadUntil(INT64_MAX, &got).ok());
    const EventStream& want = side == 0 ? left : right;
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); i += 97) {
      EXPECT_EQ(got[i].x, want[i].x);
      EXPECT_EQ(got[i].t_ns, want[i].t_ns);
      EXPECT_EQ(got[i].polarity, want[i].polarity);
    }
  }
}

TEST(VectorBag, DatasetConfigNamesTheTopics) {
  DatasetConfig c;
  const Status s = LoadDatasetConfig(std::string(EVTRACK_SOURCE_DIR) + "/configs/datasets/vector.yaml", &c);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(c.left_events_topic, "/prophesee/left/events");
  EXPECT_EQ(c.right_events_topic, "/prophesee/right/events");
  EXPECT_EQ(c.sensor_width, 640);
}

TEST(VectorBag, AnotherLayoutIsRefused) {
  EventStream left, right;
  const std::string path =
      WriteVectorBag("vector_md5.bag", "0123456789abcdef0123456789abcdef", &left, &right);
  std::unique_ptr<Sequence> seq;
  Status s = OpenSequence(path, SequenceOpenOptions(), &seq);
  if (s.ok()) {
    std::unique_ptr<EventSource> src;
    ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
    EventStream got;
    s = src->ReadUntil(INT64_MAX, &got);
  }
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("unknown message layout"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
}

}  // namespace
}  // namespace evtrack
