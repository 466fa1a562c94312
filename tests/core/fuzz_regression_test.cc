// Inputs that crashed, hung or leaked under the fuzz harnesses (tests/fuzz/
// regressions/), read through the library as a user's file would be: each
// gives a clear error (the Fuzz.* ctests of the sanitizer build also run them
// through the harnesses).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/resource.h>

#if defined(__SANITIZE_ADDRESS__)
#define EVTRACK_TEST_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define EVTRACK_TEST_LSAN 1
#endif
#endif
#ifdef EVTRACK_TEST_LSAN
#include <sanitizer/lsan_interface.h>
#endif

#include <cmath>
#include <limits>
#include <vector>

#include "core/io/aedat4.h"
#include "core/io/calib_readers.h"
#include "core/io/event_h5_datasets.h"
#include "core/io/h5_depth.h"
#include "core/io/h5_events.h"
#include "core/io/h5_filters.h"
#include "core/io/h5_probe.h"
#include "core/trajectory.h"

namespace evtrack {
namespace {

using ::testing::HasSubstr;

// Allocations made while one of these lives are not reported as leaks
// (LeakSanitizer builds; nothing otherwise).
#ifdef EVTRACK_TEST_LSAN
using LeakCheckOff = __lsan::ScopedDisabler;
#else
struct LeakCheckOff {
  LeakCheckOff() {}
};
#endif

std::string Regression(const std::string& rel) {
  return std::string(EVTRACK_SOURCE_DIR) + "/tests/fuzz/regressions/" + rel;
}

TEST(FuzzRegression, DepthWithAnAbsurdFloatSizeIsRefused) {
  // The depth dataset's float type damaged to 16388 bytes: libhdf5 1.10's
  // conversion to float32 wrote past its own buffer (fuzz_h5_depth).
  const std::string p = Regression("h5_depth/crash-hdf5-float-size-overflow");
  std::unique_ptr<H5DepthReader> r;
  const Status s = H5DepthReader::Open(p, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr(p + ": dataset 'depth' has a 16388-byte floating-point type"));
}

TEST(FuzzRegression, DepthChunksThatDecodeShortOrLieAboutTheirSizeAreRefused) {
  // Damaged chunk dims or element size: libhdf5 1.10 copied a whole chunk out
  // of a shorter decoded buffer (heap over-read; fuzz_h5_depth in a 5-s CI
  // run). h5::Read refuses impossible chunk shapes and has the head filter
  // of the pipeline fail a chunk that decodes to the wrong size.
  ASSERT_TRUE(h5::ChunkCheckActive()) << "libhdf5's deflate/shuffle could not be wrapped";
  for (const char* name : {"crash-hdf5-chunk-decodes-short", "crash-hdf5-chunk-larger-than-dataset",
                           "crash-hdf5-huge-chunk-dim"}) {
    const std::string p = Regression(std::string("h5_depth/") + name);
    std::unique_ptr<H5DepthReader> r;
    Status s = H5DepthReader::Open(p, &r);
    if (s.ok()) {
      std::vector<float> frame;
      s = r->Read(0, &frame);
    }
    ASSERT_FALSE(s.ok()) << name;
    EXPECT_THAT(s.message(), HasSubstr(p + ": ")) << name;
  }
}

TEST(FuzzRegression, DepthFilesEvtrackWritesStillRead) {
  // The same check on a well-formed file (shuffle + deflate, as the writer
  // stores depth) must not refuse anything.
  const std::string p = ::testing::TempDir() + "/evtrack_depth_check.h5";
  {
    H5DepthWriter w;
    ASSERT_TRUE(w.Open(p, 5, 3).ok());
    std::vector<float> f(15);
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < 15; ++i) f[i] = 1.0f + 0.25f * i + k;
      ASSERT_TRUE(w.Append((k + 1) * 1000, f.data()).ok());
    }
    ASSERT_TRUE(w.Close().ok());
  }
  std::unique_ptr<H5DepthReader> r;
  ASSERT_TRUE(H5DepthReader::Open(p, &r).ok());
  ASSERT_EQ(r->size(), 3u);
  std::vector<float> f;
  ASSERT_TRUE(r->Read(2, &f).ok());
  ASSERT_EQ(f.size(), 15u);
  EXPECT_FLOAT_EQ(f[14], 1.0f + 0.25f * 14 + 2);
}

TEST(FuzzRegression, DamagedLayoutMessagesAreErrorsNamingTheFile) {
  // libhdf5 leaks inside H5Dopen2 on these (suppressed by function in
  // tests/fuzz/lsan.supp, which the Fuzz.h5_* tests check with full stacks;
  // here, with ASan's fast unwinder, libhdf5's frames are not seen).
  LeakCheckOff off;
  std::unique_ptr<H5DepthReader> d;
  const std::string pd = Regression("h5_depth/leak-hdf5-layout-message");
  EXPECT_THAT(H5DepthReader::Open(pd, &d).message(), HasSubstr(pd + ": "));
  std::unique_ptr<H5EventReader> e;
  const std::string pe = Regression("h5_events/leak-hdf5-layout-message");
  EXPECT_THAT(H5EventReader::Open(pe, &e).message(), HasSubstr(pe + ": "));
}

long PeakRssKiB() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

TEST(FuzzRegression, Aedat4ZstdFrameClaimingHugeContentDoesNotAllocateIt) {
  // A 13-byte zstd frame header claiming 0x2fb528ff bytes (~800 MB) of
  // content: the reader allocated (and zeroed) all of it before finding the
  // frame damaged, > 1 s and ~800 MB per packet (fuzz_aedat4_packet).
  const uint8_t frame[] = {0x28, 0xb5, 0x2f, 0xfd, 0x96, 0xa4, 0x00, 0xff, 0xff, 0x28, 0xb5, 0x2f, 0x00};
  const long before = PeakRssKiB();
  std::vector<uint8_t> out;
  const Status s = DecompressAedat4(3, frame, sizeof(frame), "f.aedat4: packet at byte 40", &out);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(),
              HasSubstr("f.aedat4: packet at byte 40: zstd frame of 13 bytes claims 800401663 bytes"));
  // The same claim in a single-segment header (the window = the content):
  // zstd itself allocated an ~80 MB window (1.4 s under ASan).
  const uint8_t single[] = {0x28, 0xb5, 0x2f, 0xfd, 0xe0, 0x5b, 0xea, 0xfc, 0x04, 0, 0, 0, 0, 0};
  EXPECT_FALSE(DecompressAedat4(3, single, sizeof(single), "f.aedat4", &out).ok());
  EXPECT_LT(PeakRssKiB() - before, 64 * 1024) << "peak RSS grew by more than 64 MiB";
}

// h5::ReadPlan's verdict on reading all of `dataset` (Expect: 0 = read, -1 =
// refused); -2 if the file or the dataset does not open or the plan refuses
// the chunk shape.
int PlanVerdict(const std::string& path, const std::string& dataset, int* head) {
  h5::Handle file, ds;
  if (!h5::OpenFileReadOnly(path, &file).ok() || !h5::OpenDataset(file.get(), path, dataset, &ds).ok())
    return -2;
  h5::ReadPlan plan(ds.get());
  if (!plan.ok()) return -2;
  return plan.Expect(ds.get(), H5S_ALL, head) < 0 ? -1 : 0;
}

TEST(FuzzRegression, UnfilteredChunkWhoseIndexClaimsHugeSizeIsRefusedWithoutAllocatingIt) {
  // A TUM-VIE events file (no filters) whose chunk index gives events/y's one
  // 80-byte chunk a stored size of 1601531241 bytes: libhdf5 trusted it and
  // allocated 1.6 GB inside H5Dread (fuzz_tumvie, scripts/test's 5-s run).
  // h5::ReadPlan now checks unfiltered chunks' stored sizes too.
  LeakCheckOff off;
  const std::string p = Regression("tumvie/oom-hdf5-damaged-chunk-index");
  const long before = PeakRssKiB();
  H5EventLayout tumvie;
  tumvie.t_offset.clear();
  std::unique_ptr<H5EventReader> r;
  Status s = H5EventReader::Open(p, tumvie, &r);
  if (s.ok()) {
    EventStream ev;
    s = r->ReadUntil(std::numeric_limits<int64_t>::max(), &ev);
  }
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr(p + ": cannot read dataset 'events/y' at element 0"));
  EXPECT_LT(PeakRssKiB() - before, 64 * 1024) << "peak RSS grew by more than 64 MiB";
  // The read above fails either way (libhdf5 then finds the chunk short); what
  // keeps it from allocating 1.6 GB (untouched, so not in the RSS) is the
  // plan refusing the chunk before H5Dread.
  int head = 0;
  EXPECT_EQ(PlanVerdict(p, "events/y", &head), -1);
  EXPECT_EQ(PlanVerdict(p, "events/x", &head), 0);  // its chunk is intact
  EXPECT_EQ(head, -1);
}

TEST(FuzzRegression, LayoutThatCrashesLibhdf5OnOpenIsAnErrorNotACrash) {
  // events/t's layout message damaged to a chunk dimension of 0: libhdf5
  // 1.10 divides by it inside H5Dopen2 (SIGFPE, fuzz_h5_events). The open is
  // tried in a child process first; without that this test dies.
  LeakCheckOff off;
  const std::string p = Regression("h5_events/crash-hdf5-zero-chunk-dim-divides-by-zero");
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(p, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr(p + ": damaged HDF5 file: libhdf5 crashed (Floating point exception) "
                                         "opening 'events/t'"));
  // Only the prober's worker died: the files after it are read, through the
  // same prober.
  const uint64_t probers = h5::ProbersStarted();
  EXPECT_GE(probers, 1u);
  for (int k = 0; k < 3; ++k) {
    const std::string good = ::testing::TempDir() + "/evtrack_probe_" + std::to_string(k) + ".h5";
    EventStream ev;
    for (int i = 0; i < 10; ++i) ev.Append(1, 2, int64_t{1000} * (i + 1), 1);
    ASSERT_TRUE(WriteH5Events(good, ev).ok());
    std::unique_ptr<H5EventReader> g;
    ASSERT_TRUE(H5EventReader::Open(good, &g).ok()) << good;
    EXPECT_EQ(g->size(), 10u);
  }
  EXPECT_EQ(h5::ProbersStarted(), probers);
}

TEST(FuzzRegression, ChunkStoredPastTheEndOfTheFileIsRefusedBeforeLibhdf5AllocatesIt) {
  // A 4870-byte depth file whose chunk index places a 4-GB chunk in it:
  // libhdf5 allocated the 4 GB inside H5Dread (fuzz_h5_depth).
  LeakCheckOff off;
  const std::string p = Regression("h5_depth/oom-hdf5-chunk-stored-past-end-of-file");
  std::unique_ptr<H5DepthReader> r;
  Status s = H5DepthReader::Open(p, &r);
  std::vector<float> frame;
  for (size_t i = 0; s.ok() && i < r->size(); ++i) s = r->Read(i, &frame);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr(p + ": "));
  int head = 0;
  EXPECT_EQ(PlanVerdict(p, "depth", &head), -1);
}

TEST(FuzzRegression, M3edNonFiniteExtrinsicsAreAnErrorNotAnAbort) {
  // A calibration dataset damaged so that T_right_left holds NaN: OpenCV's
  // stereoRectify asserted (threw) and the program aborted (fuzz_m3ed).
  const std::string p = Regression("m3ed/crash-opencv-nonfinite-extrinsics.h5");
  std::unique_ptr<Sequence> seq;
  const Status s = OpenM3edSequence(p, DatasetConfig(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr(p + ": stereo rig: T_right_left has non-finite entries"));
}

TEST(FuzzRegression, StereoRectificationRefusesWhatOpenCvAssertsOn) {
  StereoRig rig = StereoRig();
  rig.has_right = true;
  for (PinholeCamera* c : {&rig.left, &rig.right}) {
    c->width = 346, c->height = 260, c->fx = c->fy = 200, c->cx = 173, c->cy = 130;
  }
  rig.T_right_left = SE3();
  Status s = rig.ComputeRectification();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("no translation"));
  rig.T_right_left = SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(std::nan(""), 0, 0));
  s = rig.ComputeRectification();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("non-finite"));
  rig.T_right_left = SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.1, 0, 0));
  EXPECT_TRUE(rig.ComputeRectification().ok());
}

TEST(FuzzRegression, CalibrationResolutionOutsideIntIsAnError) {
  // A DSEC cam_to_cam.yaml whose resolution held 4.8e102: casting it to int
  // was undefined behaviour (fuzz_calib_yaml, UBSan).
  const std::string p = Regression("calib_yaml/crash-ub-resolution-out-of-int.yaml");
  StereoRig rig;
  const Status s = ReadCalibrationFile(p, "", &rig);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("resolution: "));
  EXPECT_THAT(s.message(), HasSubstr("pixels is outside 1 .. 65535"));
}

TEST(FuzzRegression, DurationOfStampsFarApartDoesNotOverflow) {
  // A TUM file with stamps -3.4e9 s and 8.8e9 s (both inside the readers'
  // range): their int64 difference overflowed (fuzz_tum, UBSan).
  Trajectory t;
  t.Append(-3432720368547758080LL, SE3());
  t.Append(8800000000000000000LL, SE3());
  EXPECT_NEAR(t.DurationSec(), 12232720368.547758, 1e-3);
  Trajectory u;
  u.Append(1700000000123456789LL, SE3());
  u.Append(1700000001123456790LL, SE3());
  EXPECT_DOUBLE_EQ(u.DurationSec(), 1.000000001);  // exact where it fits
}

}  // namespace
}  // namespace evtrack
