#include "solvers/degeneracy.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "costs/alignment_cost.h"
#include "tests/solvers/synthetic_scene.h"

namespace evtrack {
namespace {

const SE3 kPose(ExpSO3(Eigen::Vector3d(0.002, -0.003, 0.001)), Eigen::Vector3d(0.004, -0.002, 0.003));

TEST(Degeneracy, CanonicalHessianEqualsCostJacobians) {
  const PinholeCamera cam = test_scene::Rig().rectified;
  const auto pts = test_scene::TexturedPoints(cam, 3);
  const auto img = test_scene::RenderNegative(cam, pts, SE3(), 2.0);
  Eigen::VectorXd r;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  EvaluateAlignment(*img, cam, pts, kPose, &r, &J, nullptr);
  const Matrix6d H_ref = J.transpose() * J;
  const DegeneracyResult d = DegeneracyAnalyzer().Analyze(*img, cam, pts, kPose);
  EXPECT_GT(d.points_valid, 1000);
  EXPECT_LT((d.H_canonical - H_ref).norm(), 1e-9 * H_ref.norm());
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(H_ref);
  EXPECT_NEAR(d.lambda_canonical, es.eigenvalues()(0), 1e-9 * es.eigenvalues()(5));
}

TEST(Degeneracy, EsvoModeIsMinimumOverBatchesOfCayleyHessian) {
  const PinholeCamera cam = test_scene::Rig().rectified;
  const auto pts = test_scene::TexturedPoints(cam, 4);
  ASSERT_GT(pts.size(), 1000u);
  const std::vector<Eigen::Vector3d> sample(pts.begin(), pts.begin() + 1000);  // 3 full batches + 100 dropped
  const auto img = test_scene::RenderNegative(cam, pts, SE3(), 2.0);
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  EvaluateAlignment(*img, cam, sample, kPose, nullptr, &J, nullptr);
  // Cayley tangent, left composition: d p / d c at 0 = -2 [p]x, i.e. the
  // rotation columns of the canonical Jacobian times 2; /255 per residual.
  J.rightCols<3>() *= 2.0;
  J /= 255.0;
  double expected = 1e300;
  for (int b = 0; b < 3; ++b) {
    const Matrix6d H = J.middleRows(b * 300, 300).transpose() * J.middleRows(b * 300, 300);
    expected = std::min(expected, Eigen::SelfAdjointEigenSolver<Matrix6d>(H).eigenvalues()(0));
  }
  const DegeneracyResult d = DegeneracyAnalyzer().Analyze(*img, cam, sample, kPose);
  EXPECT_EQ(d.esvo_batches, 3);
  EXPECT_NEAR(d.lambda_esvo, expected, 1e-9 * expected);
  // Fewer points than one batch: a single batch of all of them.
  const std::vector<Eigen::Vector3d> few(pts.begin(), pts.begin() + 200);
  EvaluateAlignment(*img, cam, few, kPose, nullptr, &J, nullptr);
  J.rightCols<3>() *= 2.0;
  J /= 255.0;
  const double lam_few = Eigen::SelfAdjointEigenSolver<Matrix6d>(J.transpose() * J).eigenvalues()(0);
  const DegeneracyResult df = DegeneracyAnalyzer().Analyze(*img, cam, few, kPose);
  EXPECT_EQ(df.esvo_batches, 1);
  EXPECT_NEAR(df.lambda_esvo, lam_few, 1e-9 * lam_few);
}

TEST(Degeneracy, HorizontalEdgesLeaveMotionAlongThemUnconstrained) {
  const PinholeCamera cam = test_scene::Rig().rectified;
  const auto lines = test_scene::HorizontalLinePoints(cam);
  const auto textured = test_scene::TexturedPoints(cam, 5);
  const auto img_lines = test_scene::RenderNegative(cam, lines, SE3(), 2.0);
  const auto img_tex = test_scene::RenderNegative(cam, textured, SE3(), 2.0);
  // Evaluate off the rendering pose, as a real initial guess is (at the
  // exact optimum the gradient of Ibar vanishes at every map point).
  const SE3 T(ExpSO3(Eigen::Vector3d(0.003, -0.002, 0.004)), Eigen::Vector3d(0.004, 0.006, -0.003));
  const DegeneracyAnalyzer a;
  const DegeneracyResult dl = a.Analyze(*img_lines, cam, lines, T);
  const DegeneracyResult dt = a.Analyze(*img_tex, cam, textured, T);
  // Translation along x (the lines' direction) is the unconstrained motion.
  EXPECT_GT(std::abs(dl.eigenvector_canonical(0)), 0.99) << dl.eigenvector_canonical.transpose();
  EXPECT_LT(dl.lambda_canonical, 1e-6 * dt.lambda_canonical);
  EXPECT_LT(dl.lambda_esvo, 1e-3 * dt.lambda_esvo);
  EXPECT_GT(dt.lambda_esvo, 0.1);
}

TEST(Degeneracy, PointsOutsideTheImageContributeNothing) {
  const PinholeCamera cam = test_scene::Rig().rectified;
  auto pts = test_scene::TexturedPoints(cam, 6);
  const auto img = test_scene::RenderNegative(cam, pts, SE3(), 2.0);
  const DegeneracyResult d0 = DegeneracyAnalyzer().Analyze(*img, cam, pts, SE3());
  pts.emplace_back(0, 0, -1.0);  // behind the camera
  pts.emplace_back(50, 0, 1.0);  // far outside
  const DegeneracyResult d1 = DegeneracyAnalyzer().Analyze(*img, cam, pts, SE3());
  EXPECT_EQ(d1.points_valid, d0.points_valid);
  EXPECT_NEAR(d1.lambda_canonical, d0.lambda_canonical, 1e-12 * d0.lambda_canonical);
  const DegeneracyResult de = DegeneracyAnalyzer().Analyze(*img, cam, {}, SE3());
  EXPECT_EQ(de.lambda_esvo, 0.0);
  EXPECT_EQ(de.points_valid, 0);
}

TEST(Degeneracy, OptionsAndModes) {
  DegeneracyOptions o;
  std::string why;
  EXPECT_TRUE(o.Check(&why));
  o.esvo_batch_size = 3;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("esvo_batch_size"), std::string::npos);
  LambdaMode m;
  EXPECT_TRUE(ParseLambdaMode("canonical", &m));
  EXPECT_EQ(m, LambdaMode::kCanonical);
  EXPECT_TRUE(ParseLambdaMode("esvo", &m));
  EXPECT_EQ(m, LambdaMode::kEsvo);
  EXPECT_FALSE(ParseLambdaMode("ESVO2", &m));
}

}  // namespace
}  // namespace evtrack
