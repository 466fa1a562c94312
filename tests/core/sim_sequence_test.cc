// Whole simulated sequences: format invariants, ground truth, depth,
// determinism, the hover sequence's event rates, the built-in cache.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/builtin.h"
#include "core/io/evtrack_format.h"
#include "core/io/sim_folder.h"
#include "core/sim/simulator.h"
#include "core/time.h"
#include "tests/test_files.h"

namespace evtrack {
namespace sim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string TempDir(const std::string& tag) { return test_files::FreshTempDir("simseq_" + tag); }
using test_files::ReadBytes;

// A small, short version of a catalogue sequence (quarter resolution).
SimulatorOptions Small(double duration_s, uint64_t seed) {
  SimulatorOptions o;
  o.width = 90;
  o.height = 68;
  o.focal_px = 52;
  o.cx = 45;
  o.cy = 34;
  o.duration_s = duration_s;
  o.seed = seed;
  o.progress = false;
  return o;
}

TEST(SimSequence, SmallSequenceSatisfiesTheFormatInvariants) {
  const std::string dir = TempDir("inv") + "/seq";
  SimulationSpec spec;
  spec.scene = SceneKind::kOffice;
  spec.motion = MotionKind::kSixDof;
  const SimulatorOptions o = Small(0.3, 5);
  SimulationSummary sum;
  Status s = SimulateToFolder("small_office_6dof", spec, o, dir, &sum);
  ASSERT_TRUE(s.ok()) << s.message();
  std::unique_ptr<Sequence> seq;
  s = OpenSequence(dir, SequenceOpenOptions(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->t_begin_ns(), o.t_begin_ns);
  EXPECT_EQ(seq->t_end_ns(), o.t_begin_ns + 300000000LL);
  EXPECT_TRUE(seq->rig().events_rectified);
  EXPECT_DOUBLE_EQ(seq->rig().baseline_m, 0.15);
  for (CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
    std::unique_ptr<EventSource> src;
    ASSERT_TRUE(seq->OpenEvents(side, &src).ok());
    EventStream ev;
    ASSERT_TRUE(src->ReadUntil(INT64_MAX, &ev).ok());
    EXPECT_EQ(ev.size(), (side == CameraSide::kLeft ? sum.left : sum.right).total);
    EXPECT_GT(ev.size(), 10000u);
    EXPECT_TRUE(ev.IsTimeSorted());
    for (size_t i = 0; i < ev.size(); ++i) {
      ASSERT_LT(ev.x()[i], o.width);
      ASSERT_LT(ev.y()[i], o.height);
      ASSERT_EQ(ev.t_ns()[i] % 1000, 0);
      ASSERT_GT(ev.t_ns()[i], seq->t_begin_ns());
      ASSERT_LE(ev.t_ns()[i], seq->t_end_ns());
    }
  }
  // Ground truth at 200 Hz on multiples of 5 ms.
  const Trajectory* gt = seq->groundtruth();
  ASSERT_NE(gt, nullptr);
  ASSERT_EQ(gt->size(), 61u);
  for (const StampedPose& p : gt->poses()) EXPECT_EQ(p.t_ns % 5000000LL, 0);
  // Depth at 20 Hz agrees with the scene geometry.
  const Scene scene = MakeSpecScene(spec, o.seed);
  const auto motion = MakeSpecMotion(spec, o.seed, scene);
  Renderer r(scene, seq->rig().rectified);
  std::unique_ptr<DepthSource> depth;
  ASSERT_TRUE(seq->OpenDepth(&depth).ok());
  ASSERT_EQ(depth->size(), 7u);
  std::vector<float> d;
  for (size_t k = 0; k < depth->size(); ++k) {
    EXPECT_EQ(depth->t_ns(k), o.t_begin_ns + static_cast<int64_t>(k) * 50000000LL);
    ASSERT_TRUE(depth->Read(k, &d).ok());
    SE3 T;
    ASSERT_TRUE(gt->Interpolate(depth->t_ns(k), &T));  // stamps coincide with ground-truth stamps
    for (int y = 0; y < o.height; y += 9)
      for (int x = 0; x < o.width; x += 9) {
        const double z = r.DepthAt(T, x, y);
        ASSERT_GT(z, 0.8);
        EXPECT_NEAR(d[y * o.width + x], z, 1e-4 * z) << "frame " << k << " pixel " << x << "," << y;
      }
  }
}

TEST(SimSequence, SameSeedIsByteIdenticalAndAnotherSeedDiffers) {
  const std::string base = TempDir("det");
  SimulationSpec spec;
  spec.scene = SceneKind::kPoster;
  spec.motion = MotionKind::kPlanar;
  SimulationSummary sum;
  ASSERT_TRUE(SimulateToFolder("p", spec, Small(0.15, 3), base + "/a", &sum).ok());
  ASSERT_TRUE(SimulateToFolder("p", spec, Small(0.15, 3), base + "/b", &sum).ok());
  ASSERT_TRUE(SimulateToFolder("p", spec, Small(0.15, 4), base + "/c", &sum).ok());
  for (const char* f : {"events/left.h5", "events/right.h5", "depth/left.h5", "groundtruth.txt", "calib.yaml",
                        "sequence.yaml"}) {
    const std::string a = ReadBytes(base + "/a/" + f);
    ASSERT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, ReadBytes(base + "/b/" + f)) << f;
  }
  EXPECT_NE(ReadBytes(base + "/a/events/left.h5"), ReadBytes(base + "/c/events/left.h5"));
  EXPECT_NE(ReadBytes(base + "/a/groundtruth.txt"), ReadBytes(base + "/c/groundtruth.txt"));
  fs::remove_all(base);
}

// simu_office_hover at full resolution (left camera, shortened timeline): the
// event rate while hovering is < 10% of the moving rate, and mostly noise.
TEST(SimSequence, HoverRateIsAFractionOfTheMovingRateAndMostlyNoise) {
  SimulationSpec spec;
  ASSERT_TRUE(BuiltinSequenceSpec("simu_office_hover", &spec).ok());
  ASSERT_EQ(spec.motion, MotionKind::kHover);
  spec.hover.hover_start_s = 0.6;
  spec.hover.ramp_s = 0.3;
  spec.hover.hover_end_s = 2.6;
  SimulatorOptions o;
  ASSERT_TRUE(BuiltinSimulatorOptions("simu_office_hover", 2.6, -1, &o).ok());
  const double noise_rate = o.events.noise_rate_hz;
  ASSERT_GT(noise_rate, 0);
  o.events.noise_rate_hz = 0;  // signal only; noise is added analytically below
  o.stereo = false;
  o.progress = false;
  const Scene scene = MakeSpecScene(spec, o.seed);
  const auto motion = MakeSpecMotion(spec, o.seed, scene);
  Simulator sim(scene, *motion, o);
  const int64_t t0 = sim.t_begin_ns();
  uint64_t moving = 0, hover = 0;
  SimulationSummary sum;
  const Status s = sim.Run(
      [&](CameraSide, const EventStream& c) {
        moving += c.SliceTime(t0 + 100000000LL, t0 + 600000000LL).size;   // 0.1 .. 0.6 s
        hover += c.SliceTime(t0 + 1100000000LL, t0 + 2500000000LL).size;  // 1.1 .. 2.5 s
        return Status::Ok();
      },
      DepthFrameFn(), "hover", &sum);
  ASSERT_TRUE(s.ok()) << s.message();
  const double pixels = o.width * o.height;
  const double moving_rate = moving / 0.5 + noise_rate * pixels;
  const double hover_signal_rate = hover / 1.4, hover_noise_rate = noise_rate * pixels;
  const double hover_rate = hover_signal_rate + hover_noise_rate;
  RecordProperty("moving_rate", std::to_string(moving_rate));
  RecordProperty("hover_rate", std::to_string(hover_rate));
  std::printf("hover sequence: moving %.0f ev/s, hover %.0f ev/s (signal %.0f, noise %.0f)\n", moving_rate,
              hover_rate, hover_signal_rate, hover_noise_rate);
  EXPECT_GT(moving_rate, 2e5);
  EXPECT_LT(hover_rate, 0.1 * moving_rate) << "hover " << hover_rate << " ev/s, moving " << moving_rate;
  EXPECT_GT(hover_noise_rate, hover_signal_rate) << "noise should dominate the hover";
  EXPECT_GT(hover_signal_rate, 0) << "the jitter still produces a few events";
}

TEST(SimSequence, BuiltinCacheGeneratesOnceUnderParallelProcesses) {
  const std::string cache = TempDir("cache");
  const char* old = std::getenv("XDG_CACHE_HOME");
  const std::string saved = old ? old : "";
  setenv("XDG_CACHE_HOME", cache.c_str(), 1);
  EXPECT_EQ(BuiltinCacheRoot(), cache + "/evtrack/sequences-v2");
  // A cache of the previous format (deflate, evtrack/sequences/) is left alone.
  const std::string v1 = cache + "/evtrack/sequences/simu_checkerboard_planar-seed3-dur0.04";
  fs::create_directories(v1);
  std::ofstream(v1 + "/sequence.yaml") << "format: evtrack\n";
  // A temporary folder left by a killed generator is cleaned up.
  const std::string stale =
      cache + "/evtrack/sequences-v2/.simu_checkerboard_planar-seed3-dur0.04.tmp-dead01";
  fs::create_directories(stale + "/events");
  // Two processes ask for the same missing sequence at once.
  pid_t kids[2];
  for (pid_t& k : kids) {
    k = fork();
    if (k == 0) {
      std::string folder;
      bool generated = false;
      const Status s = EnsureBuiltinSequence("simu_checkerboard_planar", 0.04, 3, &folder, &generated);
      _exit(!s.ok() ? 2 : (generated ? 10 : 11));
    }
  }
  int codes[2];
  for (int i = 0; i < 2; ++i) {
    int st = 0;
    waitpid(kids[i], &st, 0);
    codes[i] = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  EXPECT_TRUE((codes[0] == 10 && codes[1] == 11) || (codes[0] == 11 && codes[1] == 10))
      << codes[0] << " " << codes[1] << " (10: generated, 11: reused, 2: error)";
  const std::string folder = cache + "/evtrack/sequences-v2/simu_checkerboard_planar-seed3-dur0.04";
  EXPECT_TRUE(IsSequenceFolder(folder));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(cache + "/evtrack/sequences-v2")) {
    ++entries;
    EXPECT_THAT(e.path().filename().string(), ::testing::Not(HasSubstr(".tmp-"))) << "temporary folder left";
  }
  EXPECT_EQ(entries, 2);  // the sequence and its lock file
  EXPECT_FALSE(fs::exists(stale));
  // Opening by name reuses it.
  SequenceOpenOptions opts;
  opts.duration_s = 0.04;
  opts.seed = 3;
  std::unique_ptr<Sequence> seq;
  Status s = OpenSequence("simu_checkerboard_planar", opts, &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->path(), folder);
  EXPECT_EQ(seq->name(), "simu_checkerboard_planar");
  EXPECT_NEAR(NsToSec(seq->t_end_ns() - seq->t_begin_ns()), 0.04, 1e-9);
  EventCounts c;
  EXPECT_TRUE(seq->KnownEventCounts(CameraSide::kLeft, &c));
  EXPECT_GT(c.total, 0u);
  // The cache holds LZ4 files (filter 32004 after shuffle); the same
  // sequence written with deflate (`evtrack simulate`, and every cache of
  // version 1) reads the same events and depth.
  {
    const hid_t f = H5Fopen((folder + "/events/left.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "events/t", H5P_DEFAULT);
    const hid_t p = H5Dget_create_plist(d);
    ASSERT_EQ(H5Pget_nfilters(p), 2);
    unsigned flags = 0, config = 0;
    size_t n = 0;
    EXPECT_EQ(H5Pget_filter2(p, 1, &flags, &n, nullptr, 0, nullptr, &config), 32004);
    H5Pclose(p);
    H5Dclose(d);
    H5Fclose(f);
  }
  const std::string deflate_dir = cache + "/deflate";
  sim::SimulationSpec spec;
  ASSERT_TRUE(BuiltinSequenceSpec("simu_checkerboard_planar", &spec).ok());
  sim::SimulatorOptions so;
  ASSERT_TRUE(BuiltinSimulatorOptions("simu_checkerboard_planar", 0.04, 3, &so).ok());
  spec.hover = sim::HoverTimingForDuration(so.duration_s);
  sim::SimulationSummary summary;
  ASSERT_TRUE(sim::SimulateToFolder("simu_checkerboard_planar", spec, so, deflate_dir, &summary).ok());
  EXPECT_NE(ReadBytes(deflate_dir + "/events/left.h5"), ReadBytes(folder + "/events/left.h5"));
  std::unique_ptr<Sequence> old_format;
  ASSERT_TRUE(OpenSequenceFolder(deflate_dir, &old_format).ok());
  for (const CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
    EventStream a, b;
    std::unique_ptr<EventSource> ra, rb;
    ASSERT_TRUE(seq->OpenEvents(side, &ra).ok());
    ASSERT_TRUE(old_format->OpenEvents(side, &rb).ok());
    ASSERT_TRUE(ra->ReadUntil(seq->t_end_ns() + 1, &a).ok());
    ASSERT_TRUE(rb->ReadUntil(seq->t_end_ns() + 1, &b).ok());
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a.t_ns(), b.t_ns());
    EXPECT_EQ(a.x(), b.x());
    EXPECT_EQ(a.y(), b.y());
    EXPECT_EQ(a.polarity(), b.polarity());
  }
  std::unique_ptr<DepthSource> da, db;
  ASSERT_TRUE(seq->OpenDepth(&da).ok());
  ASSERT_TRUE(old_format->OpenDepth(&db).ok());
  ASSERT_EQ(da->size(), db->size());
  for (size_t i = 0; i < da->size(); ++i) {
    std::vector<float> fa, fb;
    ASSERT_TRUE(da->Read(i, &fa).ok());
    ASSERT_TRUE(db->Read(i, &fb).ok());
    EXPECT_EQ(fa, fb) << i;
  }
  // Unknown names are refused by name.
  s = OpenSequence("simu_office_planer", opts, &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("simu_office_planer"));
  EXPECT_EQ(BuiltinSequenceNames().size(), 8u);
  if (old)
    setenv("XDG_CACHE_HOME", saved.c_str(), 1);
  else
    unsetenv("XDG_CACHE_HOME");
  fs::remove_all(cache);
}

TEST(SimSequence, OptionsCheckAndUnwritableFolder) {
  std::string why;
  SimulatorOptions o;
  EXPECT_TRUE(o.Check(&why));
  o.duration_s = -1;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_THAT(why, HasSubstr("duration_s"));
  SimulationSpec spec;
  SimulationSummary sum;
  const Status s = SimulateToFolder("x", spec, Small(0.05, 1), "/proc/evtrack_cannot_write_here", &sum);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("/proc/evtrack_cannot_write_here"));
  sim::SimulatorOptions bad;
  EXPECT_FALSE(BuiltinSimulatorOptions("nope", 1, 1, &bad).ok());
}

}  // namespace
}  // namespace sim
}  // namespace evtrack
