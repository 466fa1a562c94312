// End-to-end checks of the alignment residuals inside a plain ceres::Solve on
// synthetic negative images rendered from a known map and pose.
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "costs/alignment_cost.h"
#include "costs/robust_loss.h"
#include "tests/costs/synthetic_scene.h"

namespace evtrack {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct SolveResult {
  SE3 T_cur_ref;
  ceres::Solver::Summary summary;
};

SolveResult Solve(const TrackingImage& image, const PinholeCamera& cam,
                  const std::vector<Eigen::Vector3d>& pts, const PoseParameterization& param,
                  const ceres::LossFunction* loss, int points_per_block, const SE3& T_init,
                  int max_iterations = 10, bool tight = false) {
  double x[7];
  param.FromPose(T_init, x);
  ceres::Problem problem(AlignmentProblemOptions());
  AlignmentCostOptions o;
  o.points_per_block = points_per_block;
  AddAlignmentResiduals(image, cam, pts, param, loss, o, x, &problem);
  ceres::Solver::Options so = AlignmentSolverOptions(max_iterations);
  if (tight) {
    so.function_tolerance = 1e-14;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-14;
  }
  SolveResult res;
  ceres::Solve(so, &problem, &res.summary);
  res.T_cur_ref = param.ToPose(x);
  return res;
}

double TranslationError(const SE3& a, const SE3& b) { return (a.translation() - b.translation()).norm(); }
double RotationError(const SE3& a, const SE3& b) {
  return RotationAngle(a.rotation().transpose() * b.rotation());
}

// The perturbation of the issue: 1 cm and 0.5 degrees (about 3 px at 1 m).
SE3 Perturb(const SE3& T, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Eigen::Vector3d dt = testing::RandomVector3(uni, &rng).normalized() * 0.01;
  const Eigen::Vector3d axis = testing::RandomVector3(uni, &rng).normalized();
  return SE3(ExpSO3(axis * 0.5 * kDeg) * T.rotation(), T.translation() + dt);
}

struct Case {
  std::string param;
  testing::ImageKind kind;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.param << (c.kind == testing::ImageKind::kTsLike ? "/ts" : "/em");
}

class RecoverPoseTest : public ::testing::TestWithParam<Case> {};

TEST_P(RecoverPoseTest, RecoversPerturbedPoseToOneMillimetre) {
  const testing::EdgeScene scene = testing::MakeEdgeScene(2000, 42);
  const auto image = testing::RenderEdgeImage(scene.cam, scene.edge_px, GetParam().kind);
  const auto param = CreatePoseParameterization(GetParam().param);
  const auto loss = CreateLoss("huber", kDefaultHuberScale);
  for (uint32_t seed : {1u, 2u, 3u}) {
    const SE3 T0 = Perturb(scene.T_cur_ref, seed);
    ASSERT_NEAR(TranslationError(T0, scene.T_cur_ref), 0.01, 1e-9);
    const SolveResult res = Solve(*image, scene.cam, scene.points_ref, *param, loss.get(), 50, T0, 100);
    EXPECT_TRUE(res.summary.IsSolutionUsable());
    EXPECT_LT(res.summary.final_cost, res.summary.initial_cost);
    EXPECT_LT(TranslationError(res.T_cur_ref, scene.T_cur_ref), 1e-3)
        << GetParam().param << " seed " << seed << "\n"
        << res.summary.BriefReport();
    EXPECT_LT(RotationError(res.T_cur_ref, scene.T_cur_ref), 0.05 * kDeg)
        << GetParam().param << " seed " << seed << "\n"
        << res.summary.BriefReport();
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllParameterizationsTsAndEm, RecoverPoseTest,
    ::testing::Values(Case{"se3", testing::ImageKind::kTsLike}, Case{"so3xr3", testing::ImageKind::kTsLike},
                      Case{"euler", testing::ImageKind::kTsLike}, Case{"cayley", testing::ImageKind::kTsLike},
                      Case{"se3", testing::ImageKind::kEmLike}, Case{"so3xr3", testing::ImageKind::kEmLike},
                      Case{"euler", testing::ImageKind::kEmLike},
                      Case{"cayley", testing::ImageKind::kEmLike}),
    [](const ::testing::TestParamInfo<Case>& info) {
      return info.param.param + (info.param.kind == testing::ImageKind::kTsLike ? "_ts" : "_em");
    });

// 30% of the map points corrupted (moved 3 cm sideways, a consistent map
// error): the robust losses stay closer to the truth than plain least squares,
// in the order none > huber > cauchy > tukey. Each solve starts at the true pose.
TEST(AlignmentSolve, RobustLossesResistThirtyPercentOutliers) {
  testing::EdgeScene scene = testing::MakeEdgeScene(2000, 7);
  const auto image = testing::RenderEdgeImage(scene.cam, scene.edge_px, testing::ImageKind::kTsLike);
  std::vector<Eigen::Vector3d> pts = scene.points_ref;
  std::mt19937 rng(99);
  std::vector<int> idx(pts.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::shuffle(idx.begin(), idx.end(), rng);
  const SE3 T_ref_cur = scene.T_cur_ref.inverse();
  const Eigen::Vector3d shift_cur(0.03, 0.0, 0.0);
  for (size_t k = 0; k < pts.size() * 3 / 10; ++k) {
    Eigen::Vector3d& p = pts[idx[k]];
    p = T_ref_cur * (scene.T_cur_ref * p + shift_cur);
  }
  const auto param = CreatePoseParameterization("se3");
  std::map<std::string, double> err;
  for (const std::string name : {"none", "huber", "cauchy", "tukey"}) {
    const auto loss = CreateLoss(name, kDefaultHuberScale);
    const SolveResult res = Solve(*image, scene.cam, pts, *param, loss.get(), 50, scene.T_cur_ref, 50);
    err[name] = TranslationError(res.T_cur_ref, scene.T_cur_ref) +
                RotationError(res.T_cur_ref, scene.T_cur_ref) * 1.0;  // 1 rad ~ 1 m at 1 m depth
  }
  // Measured (translation + rotation error, m): none 8.6e-3, huber 5.6e-3,
  // cauchy 3.6e-3, tukey 1.4e-3. Huber 50 bounds an outlier's pull but does
  // not remove it; the redescending losses nearly do.
  EXPECT_GT(err["none"], 4e-3);  // plain least squares is visibly biased
  EXPECT_LT(err["huber"], 0.8 * err["none"]);
  EXPECT_LT(err["cauchy"], err["huber"]);
  EXPECT_LT(err["tukey"], err["cauchy"]);
  EXPECT_LT(err["cauchy"], 0.5 * err["none"]);
  EXPECT_LT(err["tukey"], 0.25 * err["none"]);
  RecordProperty("bias_none_m", std::to_string(err["none"]));
  RecordProperty("bias_huber_m", std::to_string(err["huber"]));
  RecordProperty("bias_cauchy_m", std::to_string(err["cauchy"]));
  RecordProperty("bias_tukey_m", std::to_string(err["tukey"]));
}

// One block per point (Ceres applies the loss) and blocks of 50 points (the
// block applies it) take the same iterations to the same solution and cost.
TEST(AlignmentSolve, BlocksOf50MatchOneBlockPerPoint) {
  const testing::EdgeScene scene = testing::MakeEdgeScene(2000, 42);
  const auto image = testing::RenderEdgeImage(scene.cam, scene.edge_px, testing::ImageKind::kTsLike);
  for (const std::string lname : {"huber", "cauchy", "none"}) {
    const auto loss = CreateLoss(lname, kDefaultHuberScale);
    for (const std::string pname : {"se3", "euler"}) {
      const auto param = CreatePoseParameterization(pname);
      const SE3 T0 = Perturb(scene.T_cur_ref, 5);
      const SolveResult a = Solve(*image, scene.cam, scene.points_ref, *param, loss.get(), 1, T0, 10);
      const SolveResult b = Solve(*image, scene.cam, scene.points_ref, *param, loss.get(), 50, T0, 10);
      EXPECT_EQ(a.summary.iterations.size(), b.summary.iterations.size()) << lname << " " << pname;
      EXPECT_NEAR(a.summary.initial_cost, b.summary.initial_cost, 1e-10 * a.summary.initial_cost);
      EXPECT_NEAR(a.summary.final_cost, b.summary.final_cost, 1e-8 * a.summary.final_cost) << lname;
      EXPECT_LT(TranslationError(a.T_cur_ref, b.T_cur_ref), 1e-9) << lname << " " << pname;
      EXPECT_LT(RotationError(a.T_cur_ref, b.T_cur_ref), 1e-9) << lname << " " << pname;
    }
  }
}

}  // namespace
}  // namespace evtrack
