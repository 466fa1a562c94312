// FitTimeOffset on trajectories shifted by known offsets.
#include "core/eval/time_offset.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/eval/trajectory_error.h"
#include "core/time.h"

namespace evtrack {
namespace {

// A smooth 6-DoF motion, continuous in time.
SE3 MotionAt(double s) {
  const Eigen::Vector3d p(0.8 * std::sin(1.3 * s), 0.5 * std::cos(0.7 * s), 0.2 * s);
  const Eigen::Vector3d phi(0.3 * std::sin(0.5 * s), 0.2 * std::cos(0.9 * s), 0.4 * s);
  return SE3(ExpSO3(phi), p);
}

constexpr int64_t kT0 = 1000 * kNsPerSec;

// Ground truth sampled every step_ns over [0, seconds].
Trajectory Sampled(double seconds, int64_t step_ns, int64_t first_ns = 0) {
  Trajectory t;
  for (int64_t dt = first_ns; dt <= SecToNs(seconds); dt += step_ns)
    t.Append(kT0 + dt, MotionAt(NsToSec(dt)));
  return t;
}

// An estimate that lags by lag_ns: its pose stamped t is the motion at t - lag,
// seen in another world frame. Stamps at 100 Hz, 2.5 ms off the ground-truth
// grid (so snapping to the nearest ground-truth pose could not give 0).
Trajectory Lagging(double seconds, int64_t lag_ns, const SE3& T_other_world) {
  Trajectory t;
  for (int64_t dt = 2500 * kNsPerUs; dt <= SecToNs(seconds); dt += 10 * kNsPerMs)
    t.Append(kT0 + dt, T_other_world * MotionAt(NsToSec(dt - lag_ns)));
  return t;
}

const SE3 kOther(ExpSO3(Eigen::Vector3d(0.1, -0.2, 0.3)), Eigen::Vector3d(0.4, 0.1, -0.2));

TEST(TimeOffset, RecoversKnownLagsAndLeadsWithInterpolatedGroundTruth) {
  const Trajectory gt = Sampled(6.0, 5 * kNsPerMs);  // 200 Hz
  for (const int64_t lag_us : {17300, -8200, 0, 29000}) {
    const Trajectory est = Lagging(6.0, lag_us * kNsPerUs, kOther);
    TimeOffsetFit fit;
    const Status s = FitTimeOffset(gt, est, AlignmentMethod::kSe3, 0.02, 3, TimeOffsetOptions(), &fit);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_NEAR(fit.time_offset_s, lag_us * 1e-6, 1e-9) << lag_us;
    // Interpolation error only (linear over 5 ms of a ~1 m/s^2 motion: ~3 um).
    EXPECT_LT(fit.ate_rmse_m_at_offset, 2e-5) << lag_us;
    if (lag_us != 0) {
      EXPECT_GT(fit.ate_rmse_m_at_zero, 20 * fit.ate_rmse_m_at_offset) << lag_us;
    }
    EXPECT_FALSE(fit.at_bound);
    EXPECT_EQ(fit.candidates, 2001u);
    // Only poses with ground truth at every offset of +-100 ms: the first and
    // last 100 ms of the estimate drop out.
    EXPECT_LT(fit.poses, est.size());
    EXPECT_GT(fit.poses, est.size() - 22);
  }
}

TEST(TimeOffset, CoarseGridFindsTheNearestCandidateAndFlagsTheBound) {
  const Trajectory gt = Sampled(6.0, 5 * kNsPerMs);
  const Trajectory est = Lagging(6.0, 17300 * kNsPerUs, kOther);
  TimeOffsetOptions o;
  o.resolution_s = 0.002;
  TimeOffsetFit fit;
  ASSERT_TRUE(FitTimeOffset(gt, est, AlignmentMethod::kSe3, 0.02, 3, o, &fit).ok());
  EXPECT_NEAR(fit.time_offset_s, 0.018, 1e-12);
  EXPECT_EQ(fit.candidates, 101u);
  // The true lag outside the range: the best candidate is the range's end, flagged.
  o.range_s = 0.01;
  o.resolution_s = 0.001;
  ASSERT_TRUE(FitTimeOffset(gt, est, AlignmentMethod::kSe3, 0.02, 3, o, &fit).ok());
  EXPECT_NEAR(fit.time_offset_s, 0.01, 1e-12);
  EXPECT_TRUE(fit.at_bound);
}

TEST(TimeOffset, EvaluateTrajectoryReportsItBesideTheAteAtTheStamps) {
  const Trajectory gt = Sampled(6.0, 5 * kNsPerMs);
  const Trajectory est = Lagging(6.0, 21000 * kNsPerUs, kOther);
  TrajectoryEvalOptions o;
  TrajectoryErrors e;
  ASSERT_TRUE(EvaluateTrajectory(gt, est, o, &e).ok());
  EXPECT_FALSE(e.has_time_offset);
  o.fit_time_offset = true;
  ASSERT_TRUE(EvaluateTrajectory(gt, est, o, &e).ok());
  ASSERT_TRUE(e.has_time_offset);
  EXPECT_NEAR(e.time_offset.time_offset_s, 0.021, 1e-9);
  EXPECT_GT(e.ate_rmse_m, 0.005);  // 21 ms at ~1 m/s, partly absorbed by the alignment
  EXPECT_LT(e.time_offset.ate_rmse_m_at_offset, 2e-5);
}

TEST(TimeOffset, RefusesBadOptionsAndTooShortOverlapNamingTheFlag) {
  const Trajectory gt = Sampled(6.0, 5 * kNsPerMs);
  const Trajectory est = Lagging(6.0, 0, kOther);
  TimeOffsetFit fit;
  TimeOffsetOptions o;
  o.range_s = 0;
  Status s = FitTimeOffset(gt, est, AlignmentMethod::kSe3, 0.02, 3, o, &fit);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("time-offset-range"), std::string::npos) << s.message();
  o = TimeOffsetOptions();
  o.resolution_s = 0.5;
  s = FitTimeOffset(gt, est, AlignmentMethod::kSe3, 0.02, 3, o, &fit);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("time-offset-resolution"), std::string::npos) << s.message();
  o = TimeOffsetOptions();
  o.range_s = 1.0;
  o.resolution_s = 1e-7;
  EXPECT_FALSE(FitTimeOffset(gt, est, AlignmentMethod::kSe3, 0.02, 3, o, &fit).ok());
  // Range wider than half the data: no pose has ground truth at every offset.
  o = TimeOffsetOptions();
  o.range_s = 3.1;
  o.resolution_s = 0.1;
  s = FitTimeOffset(gt, est, AlignmentMethod::kSe3, 0.02, 3, o, &fit);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("at every offset"), std::string::npos) << s.message();
  // A gap in the ground truth wider than 2 max-dt: poses whose shifted stamps
  // fall into it (for some offset) are left out, not interpolated across it.
  Trajectory holey;
  for (const StampedPose& p : gt.poses())
    if (p.t_ns < kT0 + 2 * kNsPerSec || p.t_ns > kT0 + 3 * kNsPerSec) holey.Append(p.t_ns, p.T_world_cam);
  TimeOffsetFit full;
  ASSERT_TRUE(FitTimeOffset(gt, est, AlignmentMethod::kSe3, 0.02, 3, TimeOffsetOptions(), &full).ok());
  ASSERT_TRUE(FitTimeOffset(holey, est, AlignmentMethod::kSe3, 0.02, 3, TimeOffsetOptions(), &fit).ok());
  // Ground truth 1.995 .. 3.005 s missing: shifted stamps in [2.015, 2.985] s
  // have none within 20 ms, so poses in [1.915, 3.085] s drop out (117 at 100 Hz).
  EXPECT_NEAR(static_cast<double>(full.poses - fit.poses), 117.0, 1.5);
}

}  // namespace
}  // namespace evtrack
