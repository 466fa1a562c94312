// Format detection through OpenSequence (the registry in formats.cc) and the
// convert path: any readable input -> WriteSequenceFolder -> the project's
// folder format, read back exactly (a time slice of a bag here).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "core/io/evtrack_format.h"
#include "core/io/ros_msgs.h"
#include "core/io/rosbag_writer.h"
#include "core/io/sequence.h"
#include "core/time.h"

namespace evtrack {
namespace {

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + info->test_suite_name() + "_" + info->name() + "_" + name;
}

CameraInfoMsg Info(bool right) {
  CameraInfoMsg ci;
  ci.width = 346;
  ci.height = 260;
  ci.distortion_model = "plumb_bob";
  ci.D = {-0.1, 0.05, 0.001, -0.001, 0.0};
  ci.K = {220, 0, 170, 0, 221, 130, 0, 0, 1};
  ci.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  ci.P = {200, 0, 172, right ? -30.0 : 0.0, 0, 200, 131, 0, 0, 0, 1, 0};
  return ci;
}

// A stereo bag with whole-microsecond event stamps (the project format stores us).
void WriteBag(const std::string& path, EventStream* left, EventStream* right, std::vector<int64_t>* pose_t) {
  std::mt19937 rng(2);
  const int64_t t0 = 1500000000000000000LL;
  for (int s = 0; s < 2; ++s) {
    EventStream& ev = s == 0 ? *left : *right;
    int64_t t = t0;
    for (int i = 0; i < 6000; ++i) {
      t += 1000 * (rng() % 60);
      ev.Append(rng() % 346, rng() % 260, t, rng() & 1);
    }
  }
  BagWriter w;
  ASSERT_TRUE(w.Open(path, "lz4", 16384).ok());
  const uint32_t cl = w.AddConnection("/davis/left/events", "dvs_msgs/EventArray");
  const uint32_t cr = w.AddConnection("/davis/right/events", "dvs_msgs/EventArray");
  const uint32_t il = w.AddConnection("/davis/left/camera_info", "sensor_msgs/CameraInfo");
  const uint32_t ir = w.AddConnection("/davis/right/camera_info", "sensor_msgs/CameraInfo");
  const uint32_t cp = w.AddConnection("/davis/left/odometry", "nav_msgs/Odometry");
  std::vector<uint8_t> m;
  EncodeCameraInfo(Info(false), &m);
  ASSERT_TRUE(w.Write(il, t0, m).ok());
  m.clear();
  EncodeCameraInfo(Info(true), &m);
  ASSERT_TRUE(w.Write(ir, t0, m).ok());
  for (int k = 0; k <= 40; ++k) {
    PoseMsg p;
    p.header.stamp_ns = t0 + k * 5000000LL;
    p.position = Eigen::Vector3d(0.01 * k, 0, 0);
    m.clear();
    EncodeOdometry(p, &m);
    ASSERT_TRUE(w.Write(cp, p.header.stamp_ns, m).ok());
    pose_t->push_back(p.header.stamp_ns);
  }
  for (int s = 0; s < 2; ++s) {
    const EventStream& ev = s == 0 ? *left : *right;
    for (size_t i = 0; i < ev.size(); i += 500) {
      m.clear();
      EncodeEventArray(RosHeader(), 346, 260, ev.SliceIndex(i, i + 500), &m);
      ASSERT_TRUE(w.Write(s == 0 ? cl : cr, ev.t_ns()[std::min(ev.size(), i + 500) - 1], m).ok());
    }
  }
  ASSERT_TRUE(w.Close().ok());
}

TEST(ReaderFormats, DetectionAndRefusalByName) {
  const std::string bag = TempPath("a.bag");
  EventStream l, r;
  std::vector<int64_t> pt;
  WriteBag(bag, &l, &r, &pt);
  std::unique_ptr<Sequence> seq;
  Status s = OpenSequence(bag, SequenceOpenOptions(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "rosbag");
  ASSERT_NE(seq->groundtruth(), nullptr);
  EXPECT_EQ(seq->groundtruth()->size(), 41u);  // from nav_msgs/Odometry

  const std::string ecd = TempPath("ecd");
  ::mkdir(ecd.c_str(), 0755);
  std::ofstream(ecd + "/events.txt") << "0.5 1 2 1\n0.75 3 4 0\n";
  s = OpenSequence(ecd, SequenceOpenOptions(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "ecd");

  const std::string junk = TempPath("junk.dat");
  std::ofstream(junk) << "not a dataset\n";
  s = OpenSequence(junk, SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(junk + ": not a readable sequence"), std::string::npos) << s.message();
  for (const char* f : {"rosbag", "ecd", "mvsec", "dsec"})
    EXPECT_NE(s.message().find(f), std::string::npos) << f << " missing from: " << s.message();
  std::remove(bag.c_str());
}

TEST(ReaderFormats, BagSliceConvertsToTheProjectFormatExactly) {
  const std::string bag = TempPath("b.bag");
  EventStream l, r;
  std::vector<int64_t> pt;
  WriteBag(bag, &l, &r, &pt);
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence(bag, SequenceOpenOptions(), &seq).ok());
  const int64_t t0 = seq->t_begin_ns() + 50 * kNsPerMs, t1 = seq->t_begin_ns() + 150 * kNsPerMs;
  const std::string dir = TempPath("out");
  Status s = WriteSequenceFolder(*seq, dir, t0, t1);
  ASSERT_TRUE(s.ok()) << s.message();
  std::unique_ptr<Sequence> out;
  s = OpenSequence(dir, SequenceOpenOptions(), &out);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(out->format(), "evtrack");
  EXPECT_TRUE(out->has_right());
  EXPECT_NEAR(out->rig().rectified.fx, 200.0, 1e-9);
  EXPECT_NEAR(out->rig().baseline_m, 0.15, 1e-12);
  EXPECT_EQ(out->rig().left.distortion, DistortionModel::kRadTan);
  for (int side = 0; side < 2; ++side) {
    const EventStream& src = side == 0 ? l : r;
    EventStream want;
    want.Append(src.SliceTime(t0, t1));
    std::unique_ptr<EventSource> es;
    ASSERT_TRUE(out->OpenEvents(side == 0 ? CameraSide::kLeft : CameraSide::kRight, &es).ok());
    EventStream got;
    while (!es->Done()) ASSERT_TRUE(es->ReadUntil(INT64_MAX, &got).ok());
    ASSERT_EQ(got.size(), want.size()) << side;
    for (size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i].t_ns, want[i].t_ns) << i;
      ASSERT_EQ(got[i].x, want[i].x);
      ASSERT_EQ(got[i].y, want[i].y);
      ASSERT_EQ(got[i].polarity, want[i].polarity);
    }
  }
  ASSERT_NE(out->groundtruth(), nullptr);
  size_t n = 0;
  for (int64_t t : pt) n += t >= t0 && t <= t1;
  EXPECT_EQ(out->groundtruth()->size(), n);
  std::remove(bag.c_str());
}

}  // namespace
}  // namespace evtrack
