#include "solvers/track_judgement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solvers/tracker.h"

namespace evtrack {
namespace {

TrackJudgement Rules() {
  TrackerOptions o;
  o.min_valid_points = 100;
  o.max_jump_m = 0.1;
  o.max_jump_deg = 10.0;
  o.min_inlier_fraction = 0.05;
  return TrackJudgement::FromTracker(o);
}

TEST(TrackJudgement, CopiesTheTrackerThresholds) {
  TrackerOptions o;
  o.min_valid_points = 321;
  o.max_jump_m = 0.25;
  o.max_jump_deg = 3.5;
  o.min_inlier_fraction = 0.4;
  const TrackJudgement j = TrackJudgement::FromTracker(o);
  EXPECT_EQ(j.min_valid_points, 321);
  EXPECT_EQ(j.max_jump_m, 0.25);
  EXPECT_EQ(j.max_jump_deg, 3.5);
  EXPECT_EQ(j.min_inlier_fraction, 0.4);
}

TEST(TrackJudgement, TooFewSampledPoints) {
  std::string why;
  EXPECT_TRUE(Rules().EnoughSampled(100, &why));
  EXPECT_FALSE(Rules().EnoughSampled(99, &why));
  EXPECT_EQ(why, "too few valid points (99 < 100)");
}

TEST(TrackJudgement, JumpInTranslationAndRotation) {
  const TrackJudgement j = Rules();
  const SE3 init(ExpSO3(Eigen::Vector3d(0.1, -0.2, 0.3)), Eigen::Vector3d(0.5, 0.1, -1.0));
  std::string why;
  // 9.9 cm and 9.9 deg (applied on the left, as T * T_init^-1 measures) pass.
  const SE3 small(ExpSO3(Eigen::Vector3d(0, 0, 9.9 * M_PI / 180)), Eigen::Vector3d(0.099, 0, 0));
  EXPECT_TRUE(j.PlausibleSolution(init, small * init, 1.0, &why)) << why;
  const SE3 far(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0.101, 0));
  EXPECT_FALSE(j.PlausibleSolution(init, far * init, 1.0, &why));
  EXPECT_EQ(why.rfind("implausible jump (0.101 m, 0.00 deg", 0), 0u) << why;
  const SE3 turn(ExpSO3(Eigen::Vector3d(10.1 * M_PI / 180, 0, 0)), Eigen::Vector3d::Zero());
  EXPECT_FALSE(j.PlausibleSolution(init, turn * init, 1.0, &why));
  EXPECT_NE(why.find("10.10 deg"), std::string::npos) << why;
}

TEST(TrackJudgement, NonFinite) {
  std::string why;
  EXPECT_FALSE(Rules().PlausibleSolution(SE3(), SE3(), std::numeric_limits<double>::quiet_NaN(), &why));
  EXPECT_EQ(why, "non-finite solution");
  SE3 T;
  T.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Rules().PlausibleSolution(SE3(), T, 1.0, &why));
  EXPECT_EQ(why, "non-finite solution");
}

TEST(TrackJudgement, ValidAndInlierSupport) {
  std::string why;
  EXPECT_TRUE(Rules().Supported(2000, 100, 100, &why));
  EXPECT_FALSE(Rules().Supported(2000, 99, 99, &why));
  EXPECT_EQ(why, "too few valid points at the solution (99 < 100)");
  EXPECT_FALSE(Rules().Supported(2000, 1500, 99, &why));  // 99 < 0.05 * 2000
  EXPECT_EQ(why, "too few inliers at the solution (99 of 2000 < 0.05)");
}

}  // namespace
}  // namespace evtrack
