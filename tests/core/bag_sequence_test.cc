// A bag behind the Sequence interface: calibration from CameraInfo topics or
// from a dataset config, ground truth from PoseStamped, events streamed in
// time slices, evt3 packets, bags without events, damaged event messages.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "core/io/dataset_config.h"
#include "core/io/ros_msgs.h"
#include "core/io/rosbag_sequence.h"
#include "core/io/rosbag_writer.h"
#include "core/time.h"

namespace evtrack {
namespace {

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + info->test_suite_name() + "_" + info->name() + "_" + name;
}

EventStream MakeEvents(size_t n, int64_t t0, uint32_t seed, int w, int h) {
  std::mt19937 rng(seed);
  EventStream ev;
  int64_t t = t0;
  for (size_t i = 0; i < n; ++i) {
    t += rng() % 50000;
    ev.Append(rng() % w, rng() % h, t, rng() & 1);
  }
  return ev;
}

// upenn-like CameraInfo (equidistant, rectified f = 199.653, b = 0.1 m).
CameraInfoMsg MakeCameraInfo(bool right) {
  CameraInfoMsg ci;
  ci.width = 346;
  ci.height = 260;
  ci.distortion_model = "equidistant";
  ci.D = {-0.048, 0.0113, -0.0554, 0.0215};
  ci.K = {226.38, 0, 173.65, 0, 226.15, 133.73, 0, 0, 1};
  const double a = right ? -0.004 : 0.006;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int i = 0; i < 9; ++i) ci.R[i] = R(i / 3, i % 3);
  ci.P = {199.653, 0, 177.43, right ? -19.9653 : 0.0, 0, 199.653, 126.81, 0, 0, 0, 1, 0};
  return ci;
}

struct Written {
  EventStream left, right;
  std::vector<PoseMsg> poses;
};

Written WriteBag(const std::string& path, bool with_camera_info, bool with_events = true) {
  Written w;
  const int64_t t0 = 1506117000123456789LL;
  if (with_events) {
    w.left = MakeEvents(4000, t0, 1, 346, 260);
    w.right = MakeEvents(3500, t0 + 5, 2, 346, 260);
  }
  BagWriter bw;
  EXPECT_TRUE(bw.Open(path, "lz4", 8192).ok());
  const uint32_t cl = bw.AddConnection("/davis/left/events", "dvs_msgs/EventArray");
  const uint32_t cr = bw.AddConnection("/davis/right/events", "dvs_msgs/EventArray");
  const uint32_t cil = bw.AddConnection("/davis/left/camera_info", "sensor_msgs/CameraInfo");
  const uint32_t cir = bw.AddConnection("/davis/right/camera_info", "sensor_msgs/CameraInfo");
  const uint32_t cp = bw.AddConnection("/davis/left/pose", "geometry_msgs/PoseStamped");
  for (int k = 0; k < 20; ++k) {
    const int64_t t = t0 + k * 10000000LL;
    if (with_camera_info) {
      std::vector<uint8_t> m;
      EncodeCameraInfo(MakeCameraInfo(false), &m);
      EXPECT_TRUE(bw.Write(cil, t, m).ok());
      m.clear();
      EncodeCameraInfo(MakeCameraInfo(true), &m);
      EXPECT_TRUE(bw.Write(cir, t, m).ok());
    }
    PoseMsg p;
    p.header.stamp_ns = t + 3;
    p.position = Eigen::Vector3d(0.01 * k, 0.02, -0.03 * k);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.02 * k, Eigen::Vector3d::UnitX()));
    std::vector<uint8_t> m;
    EncodePoseStamped(p, &m);
    EXPECT_TRUE(bw.Write(cp, t + 1000, m).ok());
    w.poses.push_back(p);
  }
  for (int side = 0; side < 2; ++side) {
    const EventStream& ev = side == 0 ? w.left : w.right;
    for (size_t i = 0; i < ev.size(); i += 333) {
      const size_t j = std::min(ev.size(), i + 333);
      std::vector<uint8_t> m;
      RosHeader h;
      h.stamp_ns = ev.t_ns()[i];
      EncodeEventArray(h, 346, 260, ev.SliceIndex(i, j), &m);
      EXPECT_TRUE(bw.Write(side == 0 ? cl : cr, ev.t_ns()[j - 1], m).ok());
    }
  }
  EXPECT_TRUE(bw.Close().ok());
  return w;
}

EventStream ReadAllEvents(const Sequence& seq, CameraSide side, int64_t step_ns) {
  std::unique_ptr<EventSource> src;
  const Status s = seq.OpenEvents(side, &src);
  EXPECT_TRUE(s.ok()) << s.message();
  EventStream out;
  if (!src) return out;
  for (int64_t t = seq.t_begin_ns(); !src->Done(); t += step_ns) {
    const size_t before = out.size();
    const Status r = src->ReadUntil(t, &out);
    EXPECT_TRUE(r.ok()) << r.message();
    for (size_t i = before; i < out.size(); ++i) EXPECT_LT(out.t_ns()[i], t);
    if (t > seq.t_end_ns() + 100 * kNsPerSec) break;
  }
  return out;
}

void ExpectSame(const EventStream& a, const EventStream& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].t_ns, b[i].t_ns) << i;
    ASSERT_EQ(a[i].x, b[i].x) << i;
    ASSERT_EQ(a[i].y, b[i].y) << i;
    ASSERT_EQ(a[i].polarity, b[i].polarity) << i;
  }
}

TEST(BagSequence, CameraInfoCalibrationGroundTruthAndEvents) {
  const std::string path = TempPath("s.bag");
  const Written w = WriteBag(path, true);
  std::unique_ptr<Sequence> seq;
  const Status s = OpenBagSequence(path, DatasetConfig(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "rosbag");
  EXPECT_TRUE(seq->has_right());
  const StereoRig& rig = seq->rig();
  EXPECT_TRUE(rig.Check().ok());
  EXPECT_EQ(rig.left.width, 346);
  EXPECT_EQ(rig.left.distortion, DistortionModel::kEquidistant);
  EXPECT_DOUBLE_EQ(rig.rectified.fx, 199.653);
  EXPECT_NEAR(rig.baseline_m, 0.1, 1e-12);
  // T_right_left from R and P: p_rectR = p_rectL - (b, 0, 0).
  const Eigen::Vector3d p_left(0.3, -0.2, 2.0);
  const Eigen::Vector3d p_right = rig.T_right_left * p_left;
  const Eigen::Vector3d d = rig.R_rect_left * p_left - rig.R_rect_right * p_right;
  EXPECT_NEAR(d.x(), 0.1, 1e-12);
  EXPECT_NEAR(d.y(), 0.0, 1e-12);
  EXPECT_NEAR(d.z(), 0.0, 1e-12);

  const Trajectory* gt = seq->groundtruth();
  ASSERT_NE(gt, nullptr);
  ASSERT_EQ(gt->size(), w.poses.size());
  for (size_t i = 0; i < gt->size(); ++i) {
    EXPECT_EQ((*gt)[i].t_ns, w.poses[i].header.stamp_ns);
    EXPECT_NEAR(((*gt)[i].T_world_cam.translation() - w.poses[i].position).norm(), 0, 1e-15);
  }
  ExpectSame(ReadAllEvents(*seq, CameraSide::kLeft, 7 * kNsPerMs), w.left);
  ExpectSame(ReadAllEvents(*seq, CameraSide::kRight, 50 * kNsPerMs), w.right);

  const std::vector<TopicInfo> topics = seq->topics();
  ASSERT_EQ(topics.size(), 5u);
  for (const TopicInfo& t : topics) {
    if (t.name == "/davis/left/pose") {
      EXPECT_EQ(t.type, "geometry_msgs/PoseStamped");
      EXPECT_EQ(t.messages, 20u);
    }
    if (t.name == "/davis/left/events") {
      EXPECT_EQ(t.messages, (w.left.size() + 332) / 333);
    }
  }
  std::remove(path.c_str());
}

TEST(BagSequence, CalibrationAndGroundTruthOffsetFromADatasetConfig) {
  const std::string path = TempPath("rpg.bag");
  const Written w = WriteBag(path, false);
  const std::string cfg = TempPath("rpg.yaml");
  {
    std::ofstream f(cfg);
    f << "name: rpg_test\n"
         "calibration:\n"
         "  left:\n"
         "    image_width: 346\n    image_height: 260\n"
         "    camera_matrix: {rows: 3, cols: 3, data: [196.639, 0, 105.064, 0, 196.733, 72.4717, 0, 0, 1]}\n"
         "    distortion_model: plumb_bob\n"
         "    distortion_coefficients: {rows: 1, cols: 4, data: [-0.336733, 0.111789, -0.00140053, "
         "-0.000459594]}\n"
         "    rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
         "    projection_matrix: {rows: 3, cols: 4, data: [156.925, 0, 108.167, 0, 0, 156.925, 78.4205, 0, "
         "0, 0, 1, 0]}\n"
         "    T_right_left: {rows: 3, cols: 4, data: [1, 0, 0, -0.148, 0, 1, 0, 0, 0, 0, 1, 0]}\n"
         "  right:\n"
         "    image_width: 346\n    image_height: 260\n"
         "    camera_matrix: {rows: 3, cols: 3, data: [196.426, 0, 110.745, 0, 196.564, 88.1131, 0, 0, 1]}\n"
         "    distortion_model: plumb_bob\n"
         "    distortion_coefficients: {rows: 1, cols: 4, data: [-0.346294, 0.12772, -0.000272051, "
         "-0.000195801]}\n"
         "    rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
         "    projection_matrix: {rows: 3, cols: 4, data: [156.925, 0, 108.167, -23.2327, 0, 156.925, "
         "78.4205, 0, 0, 0, 1, 0]}\n"
         "groundtruth:\n"
         "  time_offset_s: 0.25\n"
         "  T_gt_leftcam: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]\n";
  }
  DatasetConfig config;
  Status s = LoadDatasetConfig(cfg, &config);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(config.name, "rpg_test");
  std::unique_ptr<Sequence> seq;
  s = OpenBagSequence(path, config, &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_DOUBLE_EQ(seq->rig().rectified.fx, 156.925);
  EXPECT_NEAR(seq->rig().baseline_m, 23.2327 / 156.925, 1e-12);
  EXPECT_EQ(seq->rig().left.distortion, DistortionModel::kRadTan);
  ASSERT_NE(seq->groundtruth(), nullptr);
  const StampedPose& p0 = (*seq->groundtruth())[0];
  EXPECT_EQ(p0.t_ns, w.poses[0].header.stamp_ns + 250000000LL);
  // T_world_leftcam = T_world_gt * T_gt_leftcam (x offset 0.5 in the gt frame, identity rotation at k = 0).
  EXPECT_NEAR((p0.T_world_cam.translation() - (w.poses[0].position + Eigen::Vector3d(0.5, 0, 0))).norm(), 0,
              1e-12);

  // A config with an unknown key names the file and the key.
  {
    std::ofstream f(cfg);
    f << "topics:\n  left_event: /x\n";
  }
  s = LoadDatasetConfig(cfg, &config);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(cfg), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("topics.left_event"), std::string::npos) << s.message();
  std::remove(path.c_str());
  std::remove(cfg.c_str());
}

TEST(BagSequence, BagWithoutEventsStillListsTopics) {
  const std::string path = TempPath("noev.bag");
  WriteBag(path, false, /*with_events=*/false);
  std::unique_ptr<Sequence> seq;
  const Status s = OpenBagSequence(path, DatasetConfig(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EventCounts c;
  c.total = 99;
  EXPECT_TRUE(seq->KnownEventCounts(CameraSide::kLeft, &c));
  EXPECT_EQ(c.total, 0u);
  EXPECT_FALSE(seq->has_right());
  // Every connection is listed, the event topics with 0 messages.
  ASSERT_EQ(seq->topics().size(), 5u);
  for (const TopicInfo& t : seq->topics()) {
    EXPECT_EQ(t.messages, t.name == "/davis/left/pose" ? 20u : 0u) << t.name;
  }
  std::unique_ptr<EventSource> src;
  const Status e = seq->OpenEvents(CameraSide::kRight, &src);
  EXPECT_FALSE(e.ok());
  EXPECT_NE(e.message().find("no right event topic"), std::string::npos) << e.message();
  EXPECT_NE(seq->name().find("uncalibrated"), std::string::npos);
}

TEST(BagSequence, Evt3EventPacketTopic) {
  const std::string path = TempPath("evt3.bag");
  std::mt19937 rng(9);
  EventStream ev;
  const int64_t t0 = 1690000000000000000LL;
  for (int i = 0; i < 5000; ++i)
    ev.Append(rng() % 640, rng() % 480, t0 + 1000LL * (i * 7 + (rng() % 3)), rng() & 1);
  ev.SortByTime();
  BagWriter bw;
  ASSERT_TRUE(bw.Open(path, "bz2").ok());
  const uint32_t c = bw.AddConnection("/event_camera/events", "event_camera_msgs/EventPacket");
  for (size_t i = 0; i < ev.size(); i += 700) {
    std::vector<uint8_t> words, msg;
    EncodeEvt3(ev.SliceIndex(i, i + 700), t0 - 123000, &words);
    EventPacketMsg pk;
    pk.header.stamp_ns = ev.t_ns()[i];
    pk.width = 640;
    pk.height = 480;
    pk.encoding = "evt3";
    EncodeEventPacket(pk, words, &msg);
    ASSERT_TRUE(bw.Write(c, ev.t_ns()[i] + 5000000, msg).ok());
  }
  ASSERT_TRUE(bw.Close().ok());
  std::unique_ptr<Sequence> seq;
  const Status s = OpenBagSequence(path, DatasetConfig(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_FALSE(seq->has_right());
  EXPECT_EQ(seq->rig().left.width, 640);
  ExpectSame(ReadAllEvents(*seq, CameraSide::kLeft, 3 * kNsPerMs), ev);
}

TEST(BagSequence, EventOutsideTheSensorIsAnErrorNamingTheMessage) {
  const std::string path = TempPath("bad.bag");
  BagWriter bw;
  ASSERT_TRUE(bw.Open(path, "none").ok());
  const uint32_t c = bw.AddConnection("/davis/left/events", "dvs_msgs/EventArray");
  EventStream ev;
  ev.Append(10, 10, 1000, 1);
  ev.Append(240, 10, 2000, 1);  // x = 240 on a 240 x 180 sensor
  std::vector<uint8_t> m;
  EncodeEventArray(RosHeader(), 240, 180, ev.All(), &m);
  ASSERT_TRUE(bw.Write(c, 3000, m).ok());
  ASSERT_TRUE(bw.Close().ok());
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenBagSequence(path, DatasetConfig(), &seq).ok());
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream out;
  const Status s = src->ReadUntil(INT64_MAX, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ": chunk at byte 4109, message at offset"), std::string::npos)
      << s.message();
  EXPECT_NE(s.message().find("event 1 at (x 240, y 10) is outside the 240 x 180 sensor"), std::string::npos)
      << s.message();
  EXPECT_EQ(out.size(), 0u);  // nothing of the bad message is delivered
}

}  // namespace
}  // namespace evtrack

namespace evtrack {
namespace {

TEST(BagSequence, OverlappingMessagesAreMergedInTimeOrder) {
  const std::string path = TempPath("overlap.bag");
  BagWriter bw;
  ASSERT_TRUE(bw.Open(path, "none").ok());
  const uint32_t c = bw.AddConnection("/davis/left/events", "dvs_msgs/EventArray");
  for (int k = 0; k < 2; ++k) {
    EventStream ev;
    for (int i = 0; i < 3; ++i) ev.Append(i, k, 1000 * (2 * i + 1 + k), k);
    std::vector<uint8_t> m;
    EncodeEventArray(RosHeader(), 240, 180, ev.All(), &m);
    ASSERT_TRUE(bw.Write(c, 10000 + k, m).ok());
  }
  ASSERT_TRUE(bw.Close().ok());
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenBagSequence(path, DatasetConfig(), &seq).ok());
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream out;
  ASSERT_TRUE(src->ReadUntil(INT64_MAX, &out).ok());
  ASSERT_EQ(out.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(out[i].t_ns, 1000 * static_cast<int64_t>(i + 1));
    EXPECT_EQ(out[i].y, i % 2);
  }
  EXPECT_TRUE(src->Done());
}

}  // namespace
}  // namespace evtrack
