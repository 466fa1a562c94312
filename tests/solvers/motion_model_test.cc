#include "solvers/vo/motion_model.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>

#include "core/eval/trajectory_error.h"
#include "core/io/sequence.h"
#include "solvers/pipeline.h"

namespace evtrack {
namespace {

constexpr int64_t kTickNs = 10'000'000;  // 100 Hz

// n poses of a camera moving with the constant body twist xi (per second),
// one tick apart, the newest at n - 1 ticks.
PoseHistory ConstantTwist(const Vector6d& xi, int n) {
  PoseHistory h;
  const SE3 T0(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
               Eigen::Vector3d(0.5, -0.2, 1.0));
  for (int k = 0; k < n; ++k) h.Push(k * kTickNs, T0 * SE3::Exp(xi * (1e-9 * k * kTickNs)));
  return h;
}

double PoseError(const SE3& a, const SE3& b) { return (a.inverse() * b).Log().norm(); }

TEST(MotionModel, BothVelocityModelsAreExactOnAConstantTwist) {
  Vector6d xi;
  xi << 0.3, -0.1, 0.2, 0.4, 0.1, -0.3;  // m/s, rad/s
  const PoseHistory h = ConstantTwist(xi, PoseHistory::kCapacity);
  const SE3 T_newest = h.poses.back().second;
  for (const char* name : {"constant_velocity", "secant_velocity"}) {
    const auto m = CreateMotionModel(name);
    EXPECT_EQ(m->name(), name);
    // One tick ahead and 2.5 ticks ahead (a non-uniform step).
    for (const double ticks : {1.0, 2.5}) {
      const int64_t t = h.poses.back().first + static_cast<int64_t>(ticks * kTickNs);
      const SE3 expect = T_newest * SE3::Exp(xi * (1e-9 * ticks * kTickNs));
      EXPECT_LT(PoseError(m->Predict(h, SE3(), t), expect), 1e-12) << name << " " << ticks;
    }
  }
}

TEST(MotionModel, SecantDampsTheNewestPosesErrorSevenfold) {
  // Pure translation at 0.2 m/s along x: the error e of the newest pose
  // enters the next prediction as e (1 + s) with constant_velocity (its step
  // repeated) and as e (1 + s / (n - 1)) with the secant over n = 8 poses.
  Vector6d xi = Vector6d::Zero();
  xi(0) = 0.2;
  PoseHistory h = ConstantTwist(xi, PoseHistory::kCapacity);
  const int64_t t = h.poses.back().first + kTickNs;
  const auto cv = CreateMotionModel("constant_velocity");
  const auto secant = CreateMotionModel("secant_velocity");
  const SE3 clean_cv = cv->Predict(h, SE3(), t);
  const SE3 clean_secant = secant->Predict(h, SE3(), t);
  const Eigen::Vector3d e(0.0, 0.001, 0.0);  // 1 mm across the motion, world frame
  h.poses.back().second = SE3(h.poses.back().second.quaternion(), h.poses.back().second.translation() + e);
  const Eigen::Vector3d d_cv = cv->Predict(h, SE3(), t).translation() - clean_cv.translation();
  const Eigen::Vector3d d_secant = secant->Predict(h, SE3(), t).translation() - clean_secant.translation();
  EXPECT_LT((d_cv - 2.0 * e).norm(), 1e-12);
  EXPECT_LT((d_secant - (1.0 + 1.0 / 7.0) * e).norm(), 1e-12);
}

TEST(MotionModel, SecantAfterARestartCountsTheMissingPosesAsStandingStill) {
  // n < 8 poses after a restart: the displacement over the n poses held,
  // spread over the full history's 7 ticks, so the velocity builds up and a
  // pose's error enters the prediction with the gain 8/7 for every n
  // (constant_velocity's 2 at n = 2).
  const auto secant = CreateMotionModel("secant_velocity");
  for (int n = 2; n <= PoseHistory::kCapacity; ++n) {
    PoseHistory h;
    for (int k = 0; k < n; ++k)
      h.Push(k * kTickNs, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.002 * k, 0, 0)));
    const int64_t t = h.poses.back().first + kTickNs;
    const double x_newest = 0.002 * (n - 1);
    // 2 mm per tick over n - 1 ticks, spread over 7.
    EXPECT_NEAR(secant->Predict(h, SE3(), t).translation().x() - x_newest, 0.002 * (n - 1) / 7.0, 1e-15) << n;
    const Eigen::Vector3d clean = secant->Predict(h, SE3(), t).translation();
    const Eigen::Vector3d e(0.0, 0.001, 0.0);
    h.poses.back().second = SE3(Eigen::Quaterniond::Identity(), h.poses.back().second.translation() + e);
    EXPECT_LT((secant->Predict(h, SE3(), t).translation() - clean - (1.0 + 1.0 / 7.0) * e).norm(), 1e-12)
        << n;
  }
  // One pose (the restart pose): that pose; none: the current pose.
  const SE3 T(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY())), Eigen::Vector3d(1, 0, 2));
  PoseHistory one;
  one.Push(0, T);
  EXPECT_LT(PoseError(secant->Predict(one, SE3(), kTickNs), T), 1e-15);
  const SE3 current(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 2, 3));
  EXPECT_LT(PoseError(secant->Predict(PoseHistory(), current, kTickNs), current), 1e-15);
}

TEST(MotionModel, SecantSpansTheWholeHistoryAsItFills) {
  // Velocity 0.1 m/s for the first poses, then 0.3 m/s for the newest step:
  // the secant's speed is the mean over the history, constant_velocity's
  // the newest step's.
  PoseHistory h;
  double x = 0.0;
  for (int k = 0; k < PoseHistory::kCapacity; ++k) {
    if (k > 0) x += (k == PoseHistory::kCapacity - 1 ? 0.003 : 0.001);
    h.Push(k * kTickNs, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(x, 0, 0)));
  }
  const int64_t t = h.poses.back().first + kTickNs;
  const double step_secant = CreateMotionModel("secant_velocity")->Predict(h, SE3(), t).translation().x() - x;
  const double step_cv = CreateMotionModel("constant_velocity")->Predict(h, SE3(), t).translation().x() - x;
  EXPECT_NEAR(step_secant, (0.001 * 6 + 0.003) / 7.0, 1e-15);
  EXPECT_NEAR(step_cv, 0.003, 1e-15);
}

TEST(MotionModel, SecantKeepsTheTsTrackerOnTheHoverWhereConstantVelocityRunsAway) {
  // The feedback the secant damps (solvers/vo/motion_model.h), on real
  // tracking: configs/trackers/ts.yaml on the first 1.1 s of
  // simu_office_hover with the ground-truth map, seed 1. As the camera slows,
  // constant_velocity's prediction carries each frame's error into the next
  // until a solve jumps more than max_jump_m (lost at 1.02 s); the secant
  // tracks every frame.
  std::unique_ptr<Sequence> seq;
  SequenceOpenOptions so;
  so.duration_s = 3.0;  // the 3-s variant of the sweeps (README "Motion model")
  ASSERT_TRUE(OpenSequence("simu_office_hover", so, &seq).ok());
  PipelineResult run[2];
  const char* models[2] = {"constant_velocity", "secant_velocity"};
  for (int k = 0; k < 2; ++k) {
    TrackerConfig config =
        TrackerConfig::FromFile(std::string(EVTRACK_SOURCE_DIR) + "/configs/trackers/ts.yaml");
    config.tracker.motion_model = models[k];
    RunOptions ro;
    ro.seed = 1;
    ro.progress = false;
    ro.end_s = 1.1;
    ro.map_source = "gt";
    const Status st = RunOfflinePipeline(*seq, config, ro, &run[k]);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  TrajectoryErrors e;
  ASSERT_TRUE(
      EvaluateTrajectory(*seq->groundtruth(), run[1].odometry.trajectory, TrajectoryEvalOptions(), &e).ok());
  std::printf("hover 1.1 s: constant_velocity %d lost; secant_velocity %d lost, ATE %.2f cm\n",
              run[0].odometry.lost_frames, run[1].odometry.lost_frames, 100 * e.ate_rmse_m);
  EXPECT_GT(run[0].odometry.lost_frames, 0);  // the runaway, reproduced
  EXPECT_EQ(run[1].odometry.lost_frames, 0);
  EXPECT_GT(e.matched_poses, 100u);
  EXPECT_LT(e.ate_rmse_m, 0.01);
}

}  // namespace
}  // namespace evtrack
