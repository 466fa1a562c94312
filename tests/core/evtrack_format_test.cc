// The project's sequence format: HDF5 events (DSEC layout) and depth, calib.yaml,
// sequence folders. Suites whose names start with H5 run under the sanitizer build.
#include "core/io/evtrack_format.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/io/h5_depth.h"
#include "core/io/h5_events.h"
#include "core/io/project_calib.h"
#include "core/time.h"

namespace evtrack {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string TempDir(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("evtrack_fmt_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Whole-microsecond events from an epoch-scale start, with bursts and gaps.
EventStream RandomEvents(size_t n, int64_t t0_ns, uint64_t seed, int width = 346, int height = 260) {
  std::mt19937_64 rng(seed);
  EventStream s;
  int64_t t = t0_ns;
  for (size_t i = 0; i < n; ++i) {
    const uint64_t r = rng();
    t += (r % 7 == 0) ? static_cast<int64_t>(r % 3000) * 1000 : static_cast<int64_t>(r % 3) * 1000;
    s.Append(static_cast<uint16_t>(rng() % width), static_cast<uint16_t>(rng() % height), t, rng() & 1);
  }
  return s;
}

void ExpectSameEvents(const EventStream& a, const EventStream& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.t_ns()[i], b.t_ns()[i]) << i;
    ASSERT_EQ(a.x()[i], b.x()[i]) << i;
    ASSERT_EQ(a.y()[i], b.y()[i]) << i;
    ASSERT_EQ(a.polarity()[i], b.polarity()[i]) << i;
  }
}

TEST(H5Events, RoundTripIsExactAndSlicesAreExact) {
  const std::string dir = TempDir("rt");
  const int64_t t0 = 1600000000123456000LL;
  const EventStream ev = RandomEvents(200000, t0, 7);
  ASSERT_TRUE(WriteH5Events(dir + "/e.h5", ev).ok());
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/e.h5", &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(r->size(), ev.size());
  EXPECT_EQ(r->t_begin_ns(), ev.t_front_ns());
  EXPECT_EQ(r->t_end_ns(), ev.t_back_ns());
  EXPECT_TRUE(r->has_ms_to_idx());
  // Read in uneven slices; every slice is exactly the events with t < end.
  EventStream back;
  int64_t end = t0;
  std::mt19937_64 rng(3);
  while (!r->Done()) {
    end += static_cast<int64_t>(rng() % 40000000);  // up to 40 ms, not on us boundaries
    const size_t before = back.size();
    ASSERT_TRUE(r->ReadUntil(end, &back).ok());
    EXPECT_EQ(back.size(), ev.LowerBound(end)) << "slice ending at " << end;
    EXPECT_GE(back.size(), before);
  }
  ExpectSameEvents(ev, back);
  // Seek uses ms_to_idx: first event at or after t.
  const int64_t mid = ev.t_ns()[ev.size() / 2] + 1;
  ASSERT_TRUE(r->Seek(mid).ok());
  EventStream tail;
  ASSERT_TRUE(r->ReadUntil(INT64_MAX, &tail).ok());
  EXPECT_EQ(tail.size(), ev.size() - ev.LowerBound(mid));
  EventCounts c;
  ASSERT_TRUE(r->CountPolarities(&c).ok());
  EXPECT_EQ(c.positive, ev.CountPositive());
  EXPECT_EQ(c.total, ev.size());
  fs::remove_all(dir);
}

TEST(H5Events, MsToIdxFollowsTheDsecDefinition) {
  const std::string dir = TempDir("ms");
  EventStream ev;
  const int64_t t0 = 5000000000LL;  // t_offset = 5 s
  for (int64_t us : {0, 10, 999, 1000, 1001, 3500, 3500, 7999}) ev.Append(1, 2, t0 + us * 1000, 1);
  ASSERT_TRUE(WriteH5Events(dir + "/e.h5", ev).ok());
  hid_t f = H5Fopen((dir + "/e.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t d = H5Dopen2(f, "ms_to_idx", H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  ASSERT_EQ(H5Sget_simple_extent_npoints(sp), 9);  // k = 0 .. floor(7999 / 1000) + 1
  std::vector<uint64_t> idx(9);
  H5Dread(d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, idx.data());
  EXPECT_EQ(idx, (std::vector<uint64_t>{0, 3, 5, 5, 7, 7, 7, 7, 8}));
  int64_t off = 0;
  hid_t o = H5Dopen2(f, "t_offset", H5P_DEFAULT);
  H5Dread(o, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &off);
  EXPECT_EQ(off, 5000000);
  H5Dclose(o);
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  fs::remove_all(dir);
}

TEST(H5Events, EmptyStreamRoundTrips) {
  const std::string dir = TempDir("empty");
  ASSERT_TRUE(WriteH5Events(dir + "/e.h5", EventStream(), 1600000000000000LL).ok());
  std::unique_ptr<H5EventReader> r;
  ASSERT_TRUE(H5EventReader::Open(dir + "/e.h5", &r).ok());
  EXPECT_EQ(r->size(), 0u);
  EXPECT_TRUE(r->Done());
  EXPECT_EQ(r->t_begin_ns(), 1600000000000000000LL);
  EventStream out;
  EXPECT_TRUE(r->ReadUntil(INT64_MAX, &out).ok());
  EXPECT_TRUE(out.empty());
  fs::remove_all(dir);
}

TEST(H5Events, SameInputGivesByteIdenticalFiles) {
  const std::string dir = TempDir("bytes");
  const EventStream ev = RandomEvents(50000, 1600000000000000000LL, 11);
  ASSERT_TRUE(WriteH5Events(dir + "/a.h5", ev).ok());
  sleep(1);  // object timestamps would differ now
  ASSERT_TRUE(WriteH5Events(dir + "/b.h5", ev).ok());
  EXPECT_EQ(ReadBytes(dir + "/a.h5"), ReadBytes(dir + "/b.h5"));
  fs::remove_all(dir);
}

TEST(H5Events, WriterRefusesUnsortedAndOutOfRangeTimes) {
  const std::string dir = TempDir("bad_w");
  H5EventWriter w;
  ASSERT_TRUE(w.Open(dir + "/e.h5", 1000).ok());
  EventStream a;
  a.Append(0, 0, 2000000, 1);
  a.Append(0, 0, 1500000, 1);
  const Status s = w.Append(a.All());
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("not time-sorted"));
  EventStream early;
  early.Append(0, 0, 999000, 1);  // before t_offset = 1000 us
  EXPECT_FALSE(w.Append(early.All()).ok());
  w.Close();
  fs::remove_all(dir);
}

// Writes a DSEC-like file by hand with one dataset altered.
void WriteCustom(const std::string& path, bool skip_p, bool x_as_float, bool short_y) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t g = H5Gcreate2(f, "events", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  auto write = [&](const char* name, hid_t type, hsize_t n) {
    hid_t sp = H5Screate_simple(1, &n, nullptr);
    hid_t d = H5Dcreate2(g, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<double> zeros(n, 0.0);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
    H5Dclose(d);
    H5Sclose(sp);
  };
  write("x", x_as_float ? H5T_IEEE_F32LE : H5T_STD_U16LE, 10);
  write("y", H5T_STD_U16LE, short_y ? 9 : 10);
  write("t", H5T_STD_U32LE, 10);
  if (!skip_p) write("p", H5T_STD_U8LE, 10);
  H5Gclose(g);
  H5Fclose(f);
}

TEST(H5EventsDamaged, MissingDatasetIsNamed) {
  const std::string dir = TempDir("miss");
  WriteCustom(dir + "/e.h5", true, false, false);
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/e.h5", &r);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr(dir + "/e.h5"));
  EXPECT_THAT(s.message(), HasSubstr("'events/p' is missing"));
  fs::remove_all(dir);
}

TEST(H5EventsDamaged, WrongTypeIsNamed) {
  const std::string dir = TempDir("type");
  WriteCustom(dir + "/e.h5", false, true, false);
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/e.h5", &r);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("'events/x' has the wrong type"));
  fs::remove_all(dir);
}

TEST(H5EventsDamaged, LengthMismatchIsNamed) {
  const std::string dir = TempDir("len");
  WriteCustom(dir + "/e.h5", false, false, true);
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/e.h5", &r);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("'events/y' has 9 elements"));
  fs::remove_all(dir);
}

TEST(H5EventsDamaged, TruncatedFileGivesAClearError) {
  const std::string dir = TempDir("trunc");
  ASSERT_TRUE(WriteH5Events(dir + "/e.h5", RandomEvents(300000, 0, 5)).ok());
  for (double frac : {0.5, 0.02}) {
    const std::string p = dir + "/cut.h5";
    fs::copy_file(dir + "/e.h5", p, fs::copy_options::overwrite_existing);
    fs::resize_file(p, static_cast<uintmax_t>(fs::file_size(p) * frac));
    std::unique_ptr<H5EventReader> r;
    Status s = H5EventReader::Open(p, &r);
    if (s.ok()) {  // header survived: reading must fail cleanly
      EventStream all;
      s = r->ReadUntil(INT64_MAX, &all);
    }
    ASSERT_FALSE(s.ok()) << "truncated to " << frac;
    EXPECT_THAT(s.message(), HasSubstr(p));
  }
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/does_not_exist.h5", &r);
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("does_not_exist.h5"));
  fs::remove_all(dir);
}

TEST(H5Depth, RoundTripExactAndErrors) {
  const std::string dir = TempDir("depth");
  const int w = 17, h = 11;
  H5DepthWriter wr;
  ASSERT_TRUE(wr.Open(dir + "/d.h5", w, h).ok());
  std::vector<std::vector<float>> frames;
  for (int k = 0; k < 3; ++k) {
    std::vector<float> d(w * h);
    for (int i = 0; i < w * h; ++i) d[i] = (i % 5 == 0) ? 0.0f : 1.0f + 0.001f * i + k;
    frames.push_back(d);
    ASSERT_TRUE(wr.Append(1600000000000000000LL + k * 50000000LL, d.data()).ok());
  }
  EXPECT_FALSE(wr.Append(1600000000000000000LL, frames[0].data()).ok());  // stamps must increase
  ASSERT_TRUE(wr.Close().ok());
  std::unique_ptr<H5DepthReader> r;
  ASSERT_TRUE(H5DepthReader::Open(dir + "/d.h5", &r).ok());
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ(r->width(), w);
  EXPECT_EQ(r->height(), h);
  EXPECT_EQ(r->t_ns(2), 1600000000100000000LL);
  EXPECT_EQ(r->Nearest(1600000000060000000LL), 1u);
  std::vector<float> back;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(r->Read(k, &back).ok());
    EXPECT_EQ(back, frames[k]);
  }
  const Status s = r->Read(3, &back);
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("out of range"));
  // A file without t_ns.
  hid_t f = H5Fcreate((dir + "/bad.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t dims[3] = {1, 2, 2};
  hid_t sp = H5Screate_simple(3, dims, nullptr);
  H5Dclose(H5Dcreate2(f, "depth", H5T_IEEE_F32LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Sclose(sp);
  H5Fclose(f);
  const Status s2 = H5DepthReader::Open(dir + "/bad.h5", &r);
  EXPECT_FALSE(s2.ok());
  EXPECT_THAT(s2.message(), HasSubstr("'t_ns' is missing"));
  fs::remove_all(dir);
}

TEST(CalibYaml, RoundTripsRectifiedAndRawRigs) {
  const std::string dir = TempDir("calib");
  StereoRig a = StereoRig::Rectified(346, 260, 200, 173, 130, 0.15);
  ASSERT_TRUE(WriteProjectCalib(dir + "/a.yaml", a).ok());
  StereoRig a2;
  Status s = ReadProjectCalib(dir + "/a.yaml", &a2);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(a2.events_rectified);
  EXPECT_TRUE(a2.has_right);
  EXPECT_EQ(a2.rectified.width, 346);
  EXPECT_DOUBLE_EQ(a2.rectified.fx, 200);
  EXPECT_DOUBLE_EQ(a2.rectified.cy, 130);
  EXPECT_NEAR(a2.baseline_m, 0.15, 1e-15);
  EXPECT_NEAR((a2.T_right_left.translation() - Eigen::Vector3d(-0.15, 0, 0)).norm(), 0, 1e-15);

  StereoRig b;
  b.left.width = b.right.width = 346;
  b.left.height = b.right.height = 260;
  b.left.fx = 226.38, b.left.fy = 226.15, b.left.cx = 173.6, b.left.cy = 133.7;
  b.left.distortion = DistortionModel::kEquidistant;
  b.left.coeffs = {-0.048, 0.011, -0.03, 0.01};
  b.right = b.left;
  b.right.cx = 174.2;
  b.T_right_left = SE3(ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.005)), Eigen::Vector3d(-0.1, 0.001, 0.002));
  ASSERT_TRUE(b.ComputeRectification().ok());
  ASSERT_TRUE(WriteProjectCalib(dir + "/b.yaml", b).ok());
  StereoRig b2;
  s = ReadProjectCalib(dir + "/b.yaml", &b2);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_FALSE(b2.events_rectified);
  EXPECT_EQ(b2.left.distortion, DistortionModel::kEquidistant);
  EXPECT_EQ(b2.left.coeffs, b.left.coeffs);
  EXPECT_NEAR((b2.R_rect_right - b.R_rect_right).norm(), 0, 1e-12);
  EXPECT_NEAR((b2.T_right_left.matrix() - b.T_right_left.matrix()).norm(), 0, 1e-12);
  EXPECT_NEAR(b2.baseline_m, b.baseline_m, 1e-12);
  EXPECT_NEAR(b2.rectified.fx, b.rectified.fx, 1e-12);
  // Same pixel mapping after the round trip.
  const Eigen::Vector2d px(40.5, 200.25);
  EXPECT_NEAR((b2.RectifyPixel(CameraSide::kRight, px) - b.RectifyPixel(CameraSide::kRight, px)).norm(), 0,
              1e-9);
  fs::remove_all(dir);
}

TEST(CalibYaml, ErrorsNameTheFileAndTheKey) {
  const std::string dir = TempDir("calib_bad");
  StereoRig rig = StereoRig::Rectified(346, 260, 200, 173, 130, 0.15);
  std::string text = ProjectCalibYaml(rig);
  auto expect_error = [&](const std::string& yaml, const std::string& key) {
    std::ofstream(dir + "/c.yaml") << yaml;
    StereoRig out;
    const Status s = ReadProjectCalib(dir + "/c.yaml", &out);
    ASSERT_FALSE(s.ok()) << key;
    EXPECT_THAT(s.message(), HasSubstr(dir + "/c.yaml"));
    EXPECT_THAT(s.message(), HasSubstr(key));
  };
  std::string t1 = text;
  t1.replace(t1.find("intrinsics: [200"), 16, "intrinsics: [ten");
  expect_error(t1, "cameras.left.intrinsics");
  expect_error(text + "colour: blue\n", "colour");
  std::string t2 = text;
  t2.replace(t2.find("distortion_model: none"), 22, "distortion_model: fisheye9");
  expect_error(t2, "distortion_model");
  fs::remove_all(dir);
}

// A tiny sequence written through SequenceFolderWriter.
std::string WriteTinyFolder(const std::string& dir, EventStream* left, EventStream* right, Trajectory* gt) {
  const StereoRig rig = StereoRig::Rectified(64, 48, 50, 32, 24, 0.1);
  const int64_t t0 = 1600000000000000000LL;
  *left = RandomEvents(30000, t0, 21, 64, 48);  // inside the sensor: readers check it
  *right = RandomEvents(25000, t0, 22, 64, 48);
  for (int k = 0; k <= 200; ++k)
    gt->Append(t0 + k * 5000000LL,
               SE3(ExpSO3(Eigen::Vector3d(0, 0.001 * k, 0)), Eigen::Vector3d(0.01 * k, 0, 0)));
  SequenceFolderWriter w;
  EXPECT_TRUE(w.Open(dir, rig, t0, true).ok());
  // In two chunks, like a streaming producer.
  const size_t half = left->size() / 2;
  EXPECT_TRUE(w.AppendEvents(CameraSide::kLeft, left->SliceIndex(0, half)).ok());
  EXPECT_TRUE(w.AppendEvents(CameraSide::kLeft, left->SliceIndex(half, left->size())).ok());
  EXPECT_TRUE(w.AppendEvents(CameraSide::kRight, right->All()).ok());
  std::vector<float> depth(64 * 48, 2.0f);
  for (int k = 0; k <= 20; ++k) EXPECT_TRUE(w.AppendDepth(t0 + k * 50000000LL, depth.data()).ok());
  YAML::Node src;
  src["note"] = "unit test";
  const int64_t t_end = std::max(left->t_back_ns(), right->t_back_ns());
  EXPECT_TRUE(w.Finish("tiny", t_end, *gt, src).ok());
  return dir;
}

TEST(SequenceFolder, WritesAndOpensThroughTheRegistry) {
  const std::string dir = TempDir("folder") + "/tiny";
  EventStream left, right;
  Trajectory gt;
  WriteTinyFolder(dir, &left, &right, &gt);
  std::unique_ptr<Sequence> seq;
  const Status s = OpenSequence(dir, SequenceOpenOptions(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "evtrack");
  EXPECT_EQ(seq->name(), "tiny");
  EXPECT_EQ(seq->t_begin_ns(), 1600000000000000000LL);
  EXPECT_TRUE(seq->has_right());
  EXPECT_TRUE(seq->has_depth());
  ASSERT_NE(seq->groundtruth(), nullptr);
  EXPECT_EQ(seq->groundtruth()->size(), gt.size());
  EventCounts c;
  ASSERT_TRUE(seq->KnownEventCounts(CameraSide::kLeft, &c));
  EXPECT_EQ(c.total, left.size());
  EXPECT_EQ(c.positive, left.CountPositive());
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kRight, &src).ok());
  EventStream back;
  for (int64_t t = seq->t_begin_ns(); !src->Done(); t += 100000000LL)
    ASSERT_TRUE(src->ReadUntil(t, &back).ok());
  ExpectSameEvents(right, back);
  EXPECT_EQ(seq->rig().rectified.fx, 50);
  std::unique_ptr<DepthSource> depth;
  ASSERT_TRUE(seq->OpenDepth(&depth).ok());
  EXPECT_EQ(depth->size(), 21u);
  fs::remove_all(fs::path(dir).parent_path());
}

TEST(SequenceFolder, WriteSequenceFolderCopiesASliceExactly) {
  const std::string base = TempDir("slice");
  EventStream left, right;
  Trajectory gt;
  WriteTinyFolder(base + "/src", &left, &right, &gt);
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence(base + "/src", SequenceOpenOptions(), &seq).ok());
  const int64_t t0 = seq->t_begin_ns() + 123456789, t1 = seq->t_begin_ns() + 654321000;
  Status s = WriteSequenceFolder(*seq, base + "/out", t0, t1);
  ASSERT_TRUE(s.ok()) << s.message();
  std::unique_ptr<Sequence> out;
  ASSERT_TRUE(OpenSequence(base + "/out", SequenceOpenOptions(), &out).ok());
  EXPECT_EQ(out->t_begin_ns(), t0);
  EXPECT_EQ(out->t_end_ns(), t1);
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(out->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream back;
  ASSERT_TRUE(src->ReadUntil(INT64_MAX, &back).ok());
  EventStream expect;
  expect.Append(left.SliceTime(t0, t1));
  ExpectSameEvents(expect, back);
  EventCounts c;
  ASSERT_TRUE(out->KnownEventCounts(CameraSide::kRight, &c));
  EXPECT_EQ(c.total, right.SliceTime(t0, t1).size);
  ASSERT_NE(out->groundtruth(), nullptr);
  for (const StampedPose& p : out->groundtruth()->poses()) {
    EXPECT_GE(p.t_ns, t0);
    EXPECT_LE(p.t_ns, t1);
  }
  std::unique_ptr<DepthSource> d;
  ASSERT_TRUE(out->OpenDepth(&d).ok());
  EXPECT_EQ(d->size(), 11u);  // frames at 150, 200, ..., 650 ms
  // The whole sequence (t1 past the end) keeps every event.
  s = WriteSequenceFolder(*seq, base + "/all", INT64_MIN, INT64_MAX);
  ASSERT_TRUE(s.ok()) << s.message();
  std::unique_ptr<Sequence> all;
  ASSERT_TRUE(OpenSequence(base + "/all", SequenceOpenOptions(), &all).ok());
  ASSERT_TRUE(all->KnownEventCounts(CameraSide::kLeft, &c));
  EXPECT_EQ(c.total, left.size());
  fs::remove_all(base);
}

TEST(SequenceFolder, DamagedFolderErrorsNameTheFile) {
  const std::string base = TempDir("dmg");
  EventStream left, right;
  Trajectory gt;
  WriteTinyFolder(base + "/s", &left, &right, &gt);
  fs::remove(base + "/s/events/right.h5");
  std::unique_ptr<Sequence> seq;
  Status s = OpenSequence(base + "/s", SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("events/right.h5"));
  std::ofstream(base + "/s/sequence.yaml") << "format: evtrack\nt_begin: soon\nt_end: 2.0\n";
  s = OpenSequence(base + "/s", SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("sequence.yaml"));
  EXPECT_THAT(s.message(), HasSubstr("t_begin"));
  fs::remove_all(base);
}

}  // namespace
}  // namespace evtrack
