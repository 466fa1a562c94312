// rpg_trajectory_evaluation's relative error: rules on small known cases, and
// against the figures rpg wrote for released trajectories (ES-PTAM: rpg desk;
// DSEC zurich_city_04_b with start_end_time.yaml and leftovers of another
// evaluation in the same folder).
#include "core/eval/rpg_relative_error.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/io/tum.h"
#include "core/time.h"

namespace evtrack {
namespace {

TEST(RpgRelativeError, StatisticsAreRpgs) {
  const RpgStatistics s = ComputeRpgStatistics({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_EQ(s.num_samples, 4u);
  EXPECT_EQ(ComputeRpgStatistics({}).num_samples, 0u);
}

TEST(RpgRelativeError, DefaultDistancesTruncateToCentimetres) {
  const std::vector<double> d = RpgDefaultDistances(4.019);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_DOUBLE_EQ(d[0], 0.40);
  EXPECT_DOUBLE_EQ(d[1], 0.80);
  EXPECT_DOUBLE_EQ(d[2], 1.20);
  EXPECT_DOUBLE_EQ(d[3], 1.60);
  EXPECT_DOUBLE_EQ(d[4], 2.00);  // 2.0095 -> 2.00
}

Trajectory Line(int n, double step_m, double scale, double t0_s = 0.0) {
  Trajectory t;
  for (int i = 0; i < n; ++i)
    t.Append(SecToNs(t0_s + 0.1 * i),
             SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(scale * step_m * i, 0, 0)));
  return t;
}

TEST(RpgRelativeError, ScaleOfSim3AlignmentIsApplied) {
  const Trajectory gt = Line(50, 0.1, 1.0);
  const Trajectory est = Line(50, 0.1, 0.5);  // half the size
  RpgRelativeErrorOptions o;
  o.distances_m = {1.0};
  RpgRelativeErrorResult r;
  ASSERT_TRUE(ComputeRpgRelativeErrors(gt, est, o, &r).ok());
  // 4.9 m of ground truth: pairs (i, i + 10) for i = 0 .. 39 and, within
  // 20 % of 1 m, (40, 49). se3: no scale, the estimate covers half of each.
  EXPECT_EQ(r.per_distance[0].trans.num_samples, 41u);
  EXPECT_NEAR(r.per_distance[0].trans.mean, (40 * 0.5 + 0.45) / 41, 1e-12);
  o.align = AlignmentMethod::kSim3;
  ASSERT_TRUE(ComputeRpgRelativeErrors(gt, est, o, &r).ok());
  EXPECT_NEAR(r.scale, 2.0, 1e-12);
  EXPECT_NEAR(r.per_distance[0].trans.max, 0.0, 1e-12);
  EXPECT_NEAR(r.gt_length_m, 4.9, 1e-12);
}

TEST(RpgRelativeError, TooLongDistanceGivesNoSamplesAndWindowCrops) {
  const Trajectory gt = Line(50, 0.1, 1.0);
  RpgRelativeErrorOptions o;
  o.distances_m = {10.0};
  RpgRelativeErrorResult r;
  ASSERT_TRUE(ComputeRpgRelativeErrors(gt, gt, o, &r).ok());
  EXPECT_EQ(r.per_distance[0].trans.num_samples, 0u);
  EXPECT_EQ(r.per_distance[0].trans.rmse, 0.0);
  // Window [1.0 s, 2.0 s] inclusive: 11 poses, 1.0 m.
  o.distances_m.clear();
  o.start_ns = SecToNs(1.0);
  o.end_ns = SecToNs(2.0);
  ASSERT_TRUE(ComputeRpgRelativeErrors(gt, gt, o, &r).ok());
  EXPECT_EQ(r.matched_poses, 11u);
  EXPECT_NEAR(r.gt_length_m, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.per_distance[0].distance_m, 0.1);
}

// rpg pairs the k-th found end index with start index k (it enumerates the
// list of found end indices): with a gap in the ground truth, start poses
// after the gap are paired with ends found for earlier starts.
TEST(RpgRelativeError, CompactedComparisonListAsRpgEnumeratesIt) {
  Trajectory gt;
  const double x[] = {0.0, 0.1, 0.2, 1.2, 1.3, 1.4, 1.5};
  for (int i = 0; i < 7; ++i)
    gt.Append(SecToNs(0.1 * i), SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x[i], 0, 0)));
  // The estimate is the ground truth with pose 4 moved by 1 cm in y.
  Trajectory est;
  for (int i = 0; i < 7; ++i)
    est.Append(gt[i].t_ns, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x[i], i == 4 ? 0.01 : 0, 0)));
  RpgRelativeErrorOptions o;
  o.distances_m = {0.2};
  RpgRelativeErrorResult r;
  ASSERT_TRUE(ComputeRpgRelativeErrors(gt, est, o, &r).ok());
  // Ends found: 0->2, 3->5, 4->6 (1, 2 have none within 0.04 m; 5, 6 neither).
  // rpg pairs (0, 2), (1, 5), (2, 6): pose 4 takes part in none of them.
  EXPECT_EQ(r.per_distance[0].trans.num_samples, 3u);
  EXPECT_NEAR(r.per_distance[0].trans.max, 0.0, 1e-12);
}

void ExpectStats(const RpgStatistics& got, const YAML::Node& want, const std::string& what) {
  const double tol = 1e-9;
  auto near = [&](double a, const char* key) {
    const double b = want[key].as<double>();
    EXPECT_NEAR(a, b, tol * std::max(1.0, std::abs(b))) << what << "." << key;
  };
  near(got.rmse, "rmse");
  near(got.mean, "mean");
  near(got.median, "median");
  near(got.std, "std");
  near(got.min, "min");
  near(got.max, "max");
  EXPECT_EQ(got.num_samples, want["num_samples"].as<size_t>()) << what;
}

TEST(RpgRelativeError, MatchesTheFiguresPublishedWithEsPtamDesk) {
  const std::string dir = std::string(EVTRACK_SOURCE_DIR) + "/tests/data/rpg/esptam_desk/";
  Trajectory gt, est;
  ASSERT_TRUE(ReadTum(dir + "stamped_groundtruth.txt", &gt).ok());
  ASSERT_TRUE(ReadTum(dir + "stamped_traj_estimate.txt", &est).ok());
  RpgRelativeErrorOptions o;  // eval_cfg.yaml: se3, all frames; no start_end_time.yaml
  RpgRelativeErrorResult r;
  const Status s = ComputeRpgRelativeErrors(gt, est, o, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  const char* files[] = {"0_4", "0_8", "1_2", "1_6", "2_0"};
  ASSERT_EQ(r.per_distance.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    const RpgRelativeError& e = r.per_distance[i];
    char name[16];
    std::snprintf(name, sizeof(name), "%3.1f", e.distance_m);
    std::string n = name;
    n[n.find('.')] = '_';
    ASSERT_EQ(n, files[i]);
    const YAML::Node y = YAML::LoadFile(dir + "relative_error_statistics_" + n + ".yaml");
    ExpectStats(e.trans, y["trans"], n + " trans");
    ExpectStats(e.trans_perc, y["trans_perc"], n + " trans_perc");
    ExpectStats(e.rot, y["rot"], n + " rot");
    ExpectStats(e.rot_deg_per_m, y["rot_deg_per_m"], n + " rot_deg_per_m");
    ExpectStats(e.yaw, y["yaw"], n + " yaw");
    ExpectStats(e.gravity, y["gravity"], n + " gravity");
  }
}

TEST(RpgRelativeError, MatchesEsPtamDsecZc04bWhereTheFilesAreThisEstimates) {
  const std::string dir = std::string(EVTRACK_SOURCE_DIR) + "/tests/data/rpg/esptam_dsec_zc04b/";
  Trajectory gt, est;
  ASSERT_TRUE(ReadTum(dir + "stamped_groundtruth.txt", &gt).ok());
  ASSERT_TRUE(ReadTum(dir + "stamped_traj_estimate.txt", &est).ok());
  RpgRelativeErrorOptions o;  // eval_cfg.yaml: se3, all frames
  const YAML::Node window = YAML::LoadFile(dir + "start_end_time.yaml");
  ASSERT_TRUE(ParseSecToNs(window["start_time_sec"].Scalar(), &o.start_ns));
  ASSERT_TRUE(ParseSecToNs(window["end_time_sec"].Scalar(), &o.end_ns));
  RpgRelativeErrorResult r;
  const Status s = ComputeRpgRelativeErrors(gt, est, o, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(r.per_distance.size(), 5u);
  const double want_m[] = {5.88, 11.77, 17.66, 23.55, 29.43};  // rpg's cache for this estimate
  for (int i = 0; i < 5; ++i) {
    const RpgRelativeError& e = r.per_distance[i];
    EXPECT_NEAR(e.distance_m, want_m[i], 1e-12);
    char name[16];
    std::snprintf(name, sizeof(name), "%.1f", e.distance_m);
    std::string n = name;
    n[n.find('.')] = '_';
    const YAML::Node y = YAML::LoadFile(dir + "relative_error_statistics_" + n + ".yaml");
    if (n == "11_8") {
      // Overwritten by the other evaluation's 11.85 m (README.md): same
      // sample count, its own figures; this estimate's are rpg's cached ones.
      EXPECT_EQ(e.trans.num_samples, y["trans"]["num_samples"].as<size_t>());
      EXPECT_NEAR(y["trans"]["rmse"].as<double>(), 17.7278442642, 1e-9);
      EXPECT_NEAR(e.trans.rmse, 0.282927953832, 1e-11);
      continue;
    }
    ExpectStats(e.trans, y["trans"], n + " trans");
    ExpectStats(e.trans_perc, y["trans_perc"], n + " trans_perc");
    ExpectStats(e.rot, y["rot"], n + " rot");
    ExpectStats(e.rot_deg_per_m, y["rot_deg_per_m"], n + " rot_deg_per_m");
    ExpectStats(e.yaw, y["yaw"], n + " yaw");
    ExpectStats(e.gravity, y["gravity"], n + " gravity");
  }
}

}  // namespace
}  // namespace evtrack
