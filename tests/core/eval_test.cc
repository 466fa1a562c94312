// Trajectory evaluation against hand-computed answers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/eval/alignment.h"
#include "core/eval/association.h"
#include "core/eval/trajectory_error.h"
#include "core/time.h"

namespace evtrack {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A 6-DoF wiggle at 100 Hz for `seconds`, stamps starting at t0_ns.
Trajectory Wiggle(double seconds, int64_t t0_ns = 1000 * kNsPerSec, int64_t step_ns = 10 * kNsPerMs) {
  Trajectory t;
  for (int64_t dt = 0; dt <= SecToNs(seconds); dt += step_ns) {
    const double s = NsToSec(dt);
    const Eigen::Vector3d p(std::sin(s), 0.5 * std::cos(0.7 * s), 0.2 * s);
    const Eigen::Vector3d phi(0.3 * std::sin(0.5 * s), 0.2 * std::cos(0.9 * s), 0.4 * s);
    t.Append(t0_ns + dt, SE3(ExpSO3(phi), p));
  }
  return t;
}

Trajectory Transformed(const Trajectory& t, const SE3& T_new_old, double scale = 1.0) {
  Trajectory out;
  for (const StampedPose& p : t.poses()) {
    SE3 q = T_new_old * p.T_world_cam;
    q.translation() = T_new_old.rotation() * (scale * p.T_world_cam.translation()) + T_new_old.translation();
    out.Append(p.t_ns, q);
  }
  return out;
}

TrajectoryErrors MustEvaluate(const Trajectory& gt, const Trajectory& est, const TrajectoryEvalOptions& o) {
  TrajectoryErrors e;
  const Status s = EvaluateTrajectory(gt, est, o, &e);
  EXPECT_TRUE(s.ok()) << s.message();
  return e;
}

TEST(Eval, IdenticalTrajectoriesGiveZero) {
  const Trajectory gt = Wiggle(5.0);
  for (const AlignmentMethod m :
       {AlignmentMethod::kSe3, AlignmentMethod::kSim3, AlignmentMethod::kPosYaw, AlignmentMethod::kNone}) {
    TrajectoryEvalOptions o;
    o.align = m;
    const TrajectoryErrors e = MustEvaluate(gt, gt, o);
    EXPECT_EQ(e.matched_poses, gt.size());
    EXPECT_NEAR(e.ate_rmse_m, 0, 1e-9) << AlignmentMethodName(m);
    EXPECT_NEAR(e.ate_max_m, 0, 1e-9);
    EXPECT_NEAR(e.rot_rmse_deg, 0, 1e-6);
    EXPECT_NEAR(e.rpe_trans_rmse_m, 0, 1e-9);
    EXPECT_NEAR(e.rpe_rot_rmse_deg, 0, 1e-6);
    // Pairs 1 s apart (401), plus the last 19 poses whose partner is the final
    // pose, 0.81..0.99 s later: within rpg's 20% tolerance.
    EXPECT_EQ(e.rpe_pairs, 420u);
    EXPECT_NEAR(e.alignment.scale, 1.0, 1e-9);
  }
}

TEST(Eval, RigidOffsetVanishesAfterSe3AndIsTheOffsetWithout) {
  const Trajectory gt = Wiggle(4.0);
  const SE3 T_off(ExpSO3(Eigen::Vector3d(0.2, -0.4, 1.1)), Eigen::Vector3d(0.3, -1.2, 0.5));
  const Trajectory est = Transformed(gt, T_off);
  TrajectoryEvalOptions o;
  TrajectoryErrors e = MustEvaluate(gt, est, o);
  EXPECT_NEAR(e.ate_rmse_m, 0, 1e-9);
  EXPECT_NEAR(e.rot_rmse_deg, 0, 1e-6);
  // The alignment is the inverse offset.
  EXPECT_NEAR((e.alignment.R - T_off.rotation().transpose()).norm(), 0, 1e-9);
  EXPECT_NEAR((e.alignment.t - T_off.inverse().translation()).norm(), 0, 1e-9);
  // RPE does not see a change of world frame.
  EXPECT_NEAR(e.rpe_trans_rmse_m, 0, 1e-9);

  // A pure translation offset without alignment: every pose is off by |t|.
  const Eigen::Vector3d t(0.03, -0.04, 0.12);  // |t| = 0.13
  const Trajectory est_t = Transformed(gt, SE3(Eigen::Matrix3d::Identity(), t));
  o.align = AlignmentMethod::kNone;
  e = MustEvaluate(gt, est_t, o);
  EXPECT_NEAR(e.ate_rmse_m, 0.13, 1e-12);
  EXPECT_NEAR(e.ate_mean_m, 0.13, 1e-12);
  EXPECT_NEAR(e.ate_median_m, 0.13, 1e-12);
  EXPECT_NEAR(e.ate_max_m, 0.13, 1e-12);
  EXPECT_NEAR(e.rot_rmse_deg, 0, 1e-9);
  o.align = AlignmentMethod::kSe3;
  EXPECT_NEAR(MustEvaluate(gt, est_t, o).ate_rmse_m, 0, 1e-9);
}

TEST(Eval, KnownScaleVanishesOnlyWithSim3) {
  const Trajectory gt = Wiggle(4.0);
  const SE3 T_off(ExpSO3(Eigen::Vector3d(0.1, 0.2, -0.3)), Eigen::Vector3d(1, 2, 3));
  const Trajectory est = Transformed(gt, T_off, 2.5);
  TrajectoryEvalOptions o;
  o.align = AlignmentMethod::kSim3;
  TrajectoryErrors e = MustEvaluate(gt, est, o);
  EXPECT_NEAR(e.ate_rmse_m, 0, 1e-9);
  EXPECT_NEAR(e.alignment.scale, 1 / 2.5, 1e-12);
  EXPECT_NEAR(e.rpe_trans_rmse_m, 0, 1e-9);  // the sim3 scale also corrects the relative motion
  o.align = AlignmentMethod::kSe3;
  e = MustEvaluate(gt, est, o);
  EXPECT_GT(e.ate_rmse_m, 0.1);
  EXPECT_NEAR(e.alignment.scale, 1.0, 0);
}

TEST(Eval, PosYawFixesYawButNotRoll) {
  const Trajectory gt = Wiggle(4.0);
  TrajectoryEvalOptions o;
  o.align = AlignmentMethod::kPosYaw;
  const Trajectory yawed =
      Transformed(gt, SE3(RpyToRotation(Eigen::Vector3d(0, 0, 40 * kDeg)), Eigen::Vector3d(1, -2, 0.5)));
  TrajectoryErrors e = MustEvaluate(gt, yawed, o);
  EXPECT_NEAR(e.ate_rmse_m, 0, 1e-9);
  EXPECT_NEAR(RotationToRpy(e.alignment.R).z(), -40 * kDeg, 1e-9);
  const Trajectory rolled =
      Transformed(gt, SE3(RpyToRotation(Eigen::Vector3d(20 * kDeg, 0, 0)), Eigen::Vector3d::Zero()));
  EXPECT_GT(MustEvaluate(gt, rolled, o).ate_rmse_m, 0.01);
  o.align = AlignmentMethod::kSe3;
  EXPECT_NEAR(MustEvaluate(gt, rolled, o).ate_rmse_m, 0, 1e-9);
}

TEST(Eval, StatisticsOfKnownPerPoseErrors) {
  // Four poses, errors 0.1, 0.2, 0.3, 0.4 m along x, no alignment.
  Trajectory gt, est;
  for (int i = 0; i < 4; ++i) {
    gt.Append(i * kNsPerSec, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(i, 0, 0)));
    est.Append(i * kNsPerSec, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(i + 0.1 * (i + 1), 0, 0)));
  }
  TrajectoryEvalOptions o;
  o.align = AlignmentMethod::kNone;
  const TrajectoryErrors e = MustEvaluate(gt, est, o);
  EXPECT_NEAR(e.ate_mean_m, 0.25, 1e-12);
  EXPECT_NEAR(e.ate_median_m, 0.25, 1e-12);
  EXPECT_NEAR(e.ate_max_m, 0.4, 1e-12);
  EXPECT_NEAR(e.ate_rmse_m, std::sqrt((0.01 + 0.04 + 0.09 + 0.16) / 4), 1e-12);
  // RPE at 1 s: each consecutive pair has 0.1 m of extra motion.
  EXPECT_EQ(e.rpe_pairs, 3u);
  EXPECT_NEAR(e.rpe_trans_rmse_m, 0.1, 1e-12);
}

TEST(Eval, RpeOverTimeAndDistanceDeltas) {
  // GT moves at 1 m/s along x; the estimate at 1.1 m/s and yaws 2 deg/s.
  Trajectory gt, est;
  for (int i = 0; i <= 500; ++i) {
    const double s = 0.01 * i;
    gt.Append(SecToNs(s), SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(s, 0, 0)));
    est.Append(SecToNs(s),
               SE3(RpyToRotation(Eigen::Vector3d(0, 0, 2 * kDeg * s)), Eigen::Vector3d(1.1 * s, 0, 0)));
  }
  // rpg's rule pairs pose i with the pose nearest to t_i + delta if within
  // 20% of delta, so near the end the separation is shorter than delta:
  // separation of pair i = min(delta, 5 s - t_i) for t_i < 5 - 0.8 delta.
  auto expected_rmse = [](double delta, double error_per_unit) {
    double s2 = 0;
    int n = 0;
    for (int i = 0; i <= 500; ++i) {
      const double t = 0.01 * i;
      if (!(5.0 - t > 0.8 * delta + 1e-9)) continue;
      const double sep = std::min(delta, 5.0 - t);
      s2 += (error_per_unit * sep) * (error_per_unit * sep);
      ++n;
    }
    return std::make_pair(n, std::sqrt(s2 / n));
  };
  TrajectoryEvalOptions o;
  o.align = AlignmentMethod::kNone;
  o.rpe_delta_s = 1.0;
  TrajectoryErrors e = MustEvaluate(gt, est, o);
  EXPECT_EQ(e.rpe_pairs, 420u);
  EXPECT_NEAR(e.rpe_rot_rmse_deg, expected_rmse(1.0, 2.0).second, 1e-9);
  Trajectory est_noyaw;
  for (const StampedPose& p : est.poses())
    est_noyaw.Append(p.t_ns, SE3(Eigen::Matrix3d::Identity(), p.T_world_cam.translation()));
  e = MustEvaluate(gt, est_noyaw, o);
  EXPECT_NEAR(e.rpe_trans_rmse_m, expected_rmse(1.0, 0.1).second, 1e-9);
  EXPECT_NEAR(e.rpe_rot_rmse_deg, 0.0, 1e-9);
  o.rpe_delta_m = 0.5;  // 0.5 m of GT path = 0.5 s
  e = MustEvaluate(gt, est_noyaw, o);
  EXPECT_EQ(static_cast<int>(e.rpe_pairs), expected_rmse(0.5, 0.1).first);
  EXPECT_EQ(e.rpe_pairs, 460u);
  EXPECT_NEAR(e.rpe_trans_rmse_m, expected_rmse(0.5, 0.1).second, 1e-9);
  o.rpe_delta_m = 100;  // longer than the path: no pair, reported as such
  e = MustEvaluate(gt, est_noyaw, o);
  EXPECT_EQ(e.rpe_pairs, 0u);
}

TEST(Eval, ComparisonIndicesFollowRpgRule) {
  const std::vector<double> acc = {0.0, 0.4, 0.9, 1.1, 1.2, 2.5};
  // delta 1, tolerance 0.2: from 0 -> 0.9 (0.1) and 1.1 (0.1) tie -> first (index 2).
  const std::vector<long> c = ComparisonIndices(acc, 1.0, 0.2);
  EXPECT_THAT(c, ::testing::ElementsAre(2, 4, -1, -1, -1, -1));
}

TEST(Eval, TimeOffsetsLargerThanMaxDtAreNotMatched) {
  const Trajectory gt = Wiggle(2.0);
  // Ground truth at 10 Hz, estimate 30 ms late: no pair within 20 ms.
  Trajectory sparse_gt;
  for (size_t i = 0; i < gt.size(); i += 10) sparse_gt.Append(gt[i].t_ns, gt[i].T_world_cam);  // 10 Hz
  Trajectory shifted;
  for (const StampedPose& p : sparse_gt.poses()) shifted.Append(p.t_ns + 30 * kNsPerMs, p.T_world_cam);
  for (const AssociationRule r : {AssociationRule::kUnique, AssociationRule::kNearest}) {
    EXPECT_TRUE(AssociatePoses(shifted, sparse_gt, 20 * kNsPerMs, r).empty()) << AssociationRuleName(r);
    EXPECT_EQ(AssociatePoses(shifted, sparse_gt, 40 * kNsPerMs, r).size(), sparse_gt.size())
        << AssociationRuleName(r);
  }
  TrajectoryEvalOptions o;
  TrajectoryErrors e;
  const Status s = EvaluateTrajectory(sparse_gt, shifted, o, &e);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), ::testing::HasSubstr("only 0 pose(s)"));
  EXPECT_THAT(s.message(), ::testing::HasSubstr("at least 3"));
}

TEST(Eval, UniqueAndNearestDifferWhereTheyShould) {
  auto at = [](std::vector<int64_t> ms) {
    Trajectory t;
    for (int64_t m : ms) t.Append(m * kNsPerMs, SE3::Identity());
    return t;
  };
  // Two estimates near one gt pose: unique keeps the closer one, nearest both.
  const Trajectory est = at({1000, 1004});
  const Trajectory gt = at({0, 1003, 2000});
  std::vector<PoseMatch> u = AssociatePoses(est, gt, 20 * kNsPerMs, AssociationRule::kUnique);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(u[0].est_index, 1u);
  EXPECT_EQ(u[0].gt_index, 1u);
  std::vector<PoseMatch> n = AssociatePoses(est, gt, 20 * kNsPerMs, AssociationRule::kNearest);
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[0].gt_index, 1u);
  EXPECT_EQ(n[1].gt_index, 1u);
  // Greedy closest-first: est 10 is 4 ms from gt 6, est 0 is 6 ms: est 10 wins.
  u = AssociatePoses(at({0, 10}), at({6}), 20 * kNsPerMs, AssociationRule::kUnique);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(u[0].est_index, 1u);
  // Boundary: |dt| == max-dt is matched by evo (<=), not by rpg (<).
  EXPECT_EQ(AssociatePoses(at({0, 100}), at({20, 120}), 20 * kNsPerMs, AssociationRule::kNearest).size(), 2u);
  EXPECT_EQ(AssociatePoses(at({0, 100}), at({20, 120}), 20 * kNsPerMs, AssociationRule::kUnique).size(), 0u);
  // evo walks the shorter list: gt shorter -> every gt pose gets its nearest estimate.
  n = AssociatePoses(at({0, 5, 10, 15}), at({4, 14}), 20 * kNsPerMs, AssociationRule::kNearest);
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[0].est_index, 1u);
  EXPECT_EQ(n[1].est_index, 3u);
  // Tie in nearest: first index wins (numpy argmin).
  n = AssociatePoses(at({5}), at({0, 10}), 20 * kNsPerMs, AssociationRule::kNearest);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].gt_index, 0u);
}

TEST(Eval, RefusesUnsortedAndTooFewMatches) {
  Trajectory gt = Wiggle(1.0);
  Trajectory unsorted = gt;
  std::swap(unsorted.mutable_poses()[3], unsorted.mutable_poses()[4]);
  TrajectoryEvalOptions o;
  TrajectoryErrors e;
  Status s = EvaluateTrajectory(gt, unsorted, o, &e);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), ::testing::HasSubstr("not strictly increasing"));
  Trajectory two;
  two.Append(gt[0].t_ns, gt[0].T_world_cam);
  two.Append(gt[1].t_ns, gt[1].T_world_cam);
  s = EvaluateTrajectory(gt, two, o, &e);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), ::testing::HasSubstr("only 2 pose(s)"));
  o.max_dt_s = 0;
  EXPECT_FALSE(EvaluateTrajectory(gt, gt, o, &e).ok());
}

TEST(Eval, AlignmentParsersRoundTrip) {
  for (const char* n : {"se3", "sim3", "posyaw", "none"}) {
    AlignmentMethod m;
    ASSERT_TRUE(ParseAlignmentMethod(n, &m));
    EXPECT_STREQ(AlignmentMethodName(m), n);
  }
  AlignmentMethod m;
  EXPECT_FALSE(ParseAlignmentMethod("SE3x", &m));
  AssociationRule r;
  EXPECT_TRUE(ParseAssociationRule("nearest", &r));
  EXPECT_FALSE(ParseAssociationRule("closest", &r));
}

}  // namespace
}  // namespace evtrack
