#include "costs/alignment_cost.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "costs/alignment_cost_internal.h"
#include "costs/robust_loss.h"
#include "tests/costs/synthetic_scene.h"

namespace evtrack {
namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Eval {
  Eigen::VectorXd r;
  RowMat J;  // ambient
};

Eval EvaluateRaw(ceres::CostFunction* cost, const double* x, int A, bool jac = true) {
  Eval e;
  e.r.resize(cost->num_residuals());
  e.J.resize(cost->num_residuals(), A);
  const double* params[1] = {x};
  double* jacs[1] = {e.J.data()};
  EXPECT_TRUE(cost->Evaluate(params, e.r.data(), jac ? jacs : nullptr));
  return e;
}

class CostParamTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    param_ = CreatePoseParameterization(GetParam());
    cam_ = testing::SimuCamera();
    image_ = testing::MakeBlobImage(cam_, 25, 7);
  }
  std::unique_ptr<PoseParameterization> param_;
  PinholeCamera cam_;
  std::unique_ptr<TrackingImage> image_;
};

// Analytic ambient Jacobians equal autodiff; tangent-space Jacobians
// (J_ambient * PlusJacobian) equal central differences along Plus, both to
// 1e-6 relative, at random poses and points, for blocks of 1 and of 50 points.
TEST_P(CostParamTest, AnalyticJacobianEqualsAutodiffAndCentralDifferences) {
  std::mt19937 rng(11);
  const int A = param_->ambient_size();
  for (int trial = 0; trial < 5; ++trial) {
    const SE3 T = testing::RandomPose(&rng, 0.6, 0.3);
    const std::vector<Eigen::Vector3d> pts = testing::RandomVisiblePoints(cam_, T, 50, 5.0, &rng);
    Eigen::VectorXd x(A);
    param_->FromPose(T, x.data());
    for (int n : {1, 50}) {
      std::unique_ptr<ceres::CostFunction> analytic(
          internal::CreateAnalyticAlignmentCost(*image_, cam_, pts.data(), n, *param_));
      std::unique_ptr<ceres::CostFunction> autodiff(
          internal::CreateAutodiffAlignmentCost(*image_, cam_, pts.data(), n, *param_));
      ASSERT_EQ(analytic->num_residuals(), n);
      const Eval a = EvaluateRaw(analytic.get(), x.data(), A);
      const Eval d = EvaluateRaw(autodiff.get(), x.data(), A);
      EXPECT_LT((a.r - d.r).norm(), 1e-9 * a.r.norm());
      for (int i = 0; i < n; ++i) {
        EXPECT_LT((a.J.row(i) - d.J.row(i)).norm(), 1e-6 * a.J.row(i).norm() + 1e-12) << "point " << i;
      }
      RowMat P(A, 6);
      ASSERT_TRUE(param_->manifold()->PlusJacobian(x.data(), P.data()));
      const RowMat Jt = a.J * P;
      const double h = 1e-6;
      RowMat fd(n, 6);
      for (int k = 0; k < 6; ++k) {
        Eigen::VectorXd xp(A), xm(A);
        Vector6d dk = Vector6d::Unit(k) * h;
        ASSERT_TRUE(param_->manifold()->Plus(x.data(), dk.data(), xp.data()));
        dk = -dk;
        ASSERT_TRUE(param_->manifold()->Plus(x.data(), dk.data(), xm.data()));
        fd.col(k) = (EvaluateRaw(analytic.get(), xp.data(), A, false).r -
                     EvaluateRaw(analytic.get(), xm.data(), A, false).r) /
                    (2 * h);
      }
      // The block caches the samples of the last pose: evaluating x again
      // after other poses gives the first result exactly.
      const Eval again = EvaluateRaw(analytic.get(), x.data(), A);
      EXPECT_EQ((again.r - a.r).norm(), 0.0);
      EXPECT_EQ((again.J - a.J).norm(), 0.0);
      // 1e-6 relative, plus a floor of 1e-7 for double round-off in the
      // differences (|r| ~ 255, h = 1e-6) at the rare points of zero gradient.
      int strong = 0;
      for (int i = 0; i < n; ++i) {
        strong += Jt.row(i).norm() > 10.0;
        EXPECT_LT((Jt.row(i) - fd.row(i)).norm(), 1e-6 * Jt.row(i).norm() + 1e-7) << "point " << i;
      }
      EXPECT_GE(strong, n * 9 / 10);  // the test image has gradients almost everywhere
    }
  }
}

// EvaluateAlignment's canonical Jacobian equals J_ambient * CanonicalJacobian
// and central differences along Exp(xi) * T.
TEST_P(CostParamTest, CanonicalJacobianOfEvaluateAlignment) {
  std::mt19937 rng(12);
  const int A = param_->ambient_size();
  const SE3 T = testing::RandomPose(&rng, 0.6, 0.3);
  const std::vector<Eigen::Vector3d> pts = testing::RandomVisiblePoints(cam_, T, 40, 5.0, &rng);
  Eigen::VectorXd r;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  std::vector<uint8_t> valid;
  EvaluateAlignment(*image_, cam_, pts, T, &r, &J, &valid);
  EXPECT_THAT(valid, ::testing::Each(1));
  Eigen::VectorXd x(A);
  param_->FromPose(T, x.data());
  std::unique_ptr<ceres::CostFunction> analytic(
      internal::CreateAnalyticAlignmentCost(*image_, cam_, pts.data(), 40, *param_));
  const Eval a = EvaluateRaw(analytic.get(), x.data(), A);
  RowMat C(A, 6);
  param_->CanonicalJacobian(x.data(), C.data());
  const RowMat via_param = a.J * C;
  EXPECT_LT((r - a.r).norm(), 1e-9 * r.norm());
  for (int i = 0; i < 40; ++i) {
    EXPECT_LT((via_param.row(i) - J.row(i)).norm(), 1e-6 * J.row(i).norm() + 1e-9);
  }
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::VectorXd rp, rm;
    EvaluateAlignment(*image_, cam_, pts, SE3::Exp(h * Vector6d::Unit(k)) * T, &rp, nullptr, nullptr);
    EvaluateAlignment(*image_, cam_, pts, SE3::Exp(-h * Vector6d::Unit(k)) * T, &rm, nullptr, nullptr);
    const Eigen::VectorXd fd = (rp - rm) / (2 * h);
    for (int i = 0; i < 40; ++i) EXPECT_NEAR(fd[i], J(i, k), 1e-6 * J.row(i).norm() + 1e-7) << "k=" << k;
  }
}

INSTANTIATE_TEST_SUITE_P(AllParameterizations, CostParamTest,
                         ::testing::Values("se3", "so3xr3", "euler", "cayley"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// Points behind the camera, outside the image or outside the valid mask give
// 255 with a zero Jacobian and valid = 0; leaving the image never lowers a
// residual, also next to a step where Catmull-Rom overshoots.
TEST(AlignmentCost, OutsideImageOrMaskGivesBlankResidualAndZeroJacobian) {
  const PinholeCamera cam = testing::SimuCamera();
  std::vector<uint8_t> mask(static_cast<size_t>(cam.width) * cam.height, 1);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < 40; ++x) mask[y * cam.width + x] = 0;  // left band invalid
  const auto image = testing::MakeBlobImage(cam, 25, 7, mask);
  const auto param = CreatePoseParameterization("se3");
  const SE3 T = SE3::Identity();
  auto at_pixel = [&](double u, double v, double z) {
    return Eigen::Vector3d((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z);
  };
  const std::vector<Eigen::Vector3d> pts = {
      at_pixel(100, 100, 2.0),              // inside
      Eigen::Vector3d(0.1, 0.1, -1.0),      // behind
      Eigen::Vector3d(0.0, 0.0, 0.0),       // at the centre of projection
      at_pixel(cam.width + 3.0, 100, 1.0),  // right of the image
      at_pixel(100, -0.5, 1.0),             // above
      at_pixel(20, 100, 1.0),               // inside the image, outside the mask
  };
  Eigen::VectorXd r;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  std::vector<uint8_t> valid;
  EvaluateAlignment(*image, cam, pts, T, &r, &J, &valid);
  EXPECT_THAT(valid, ::testing::ElementsAre(1, 0, 0, 0, 0, 0));
  EXPECT_LT(r[0], 255.0);
  EXPECT_GT(J.row(0).norm(), 0.0);
  for (int i = 1; i < 6; ++i) {
    EXPECT_EQ(r[i], kBlankResidual) << i;
    EXPECT_EQ(J.row(i).norm(), 0.0) << i;
  }
  double x[7];
  param->FromPose(T, x);
  for (bool autodiff : {false, true}) {
    std::unique_ptr<ceres::CostFunction> cost(
        autodiff ? internal::CreateAutodiffAlignmentCost(*image, cam, pts.data(), 6, *param)
                 : internal::CreateAnalyticAlignmentCost(*image, cam, pts.data(), 6, *param));
    const Eval e = EvaluateRaw(cost.get(), x, 7);
    for (int i = 1; i < 6; ++i) {
      EXPECT_EQ(e.r[i], kBlankResidual);
      EXPECT_EQ(e.J.row(i).norm(), 0.0);
    }
  }

  // A hard step 0 | 255: the bicubic overshoots above 255 on the blank side;
  // every in-image residual is clamped to <= 255 = the residual outside.
  std::vector<float> step(static_cast<size_t>(cam.width) * cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int xx = 0; xx < cam.width; ++xx) step[y * cam.width + xx] = xx < 170 ? 0.0f : 255.0f;
  const TrackingImage step_image(cam.width, cam.height, step, {}, 0);
  double raw_max = 0.0;
  std::vector<Eigen::Vector3d> scan;
  for (double u = 160; u < 180; u += 0.05) {
    scan.push_back(at_pixel(u, 100, 1.0));
    double v;
    step_image.Sample(u, 100.0, &v, nullptr, nullptr);
    raw_max = std::max(raw_max, v);
  }
  EXPECT_GT(raw_max, 255.0);  // the overshoot exists
  EvaluateAlignment(step_image, cam, scan, T, &r, nullptr, nullptr);
  EXPECT_LE(r.maxCoeff(), kBlankResidual);
}

// The cost of a problem never decreases when a point leaves the image: sweep
// a pose so that part of the map moves out, and compare each point's residual
// with the image maximum.
TEST(AlignmentCost, LeavingTheImageNeverLowersTheCost) {
  const PinholeCamera cam = testing::SimuCamera();
  const auto image = testing::MakeBlobImage(cam, 25, 9);
  std::mt19937 rng(3);
  const std::vector<Eigen::Vector3d> pts = testing::RandomVisiblePoints(cam, SE3::Identity(), 200, 0.0, &rng);
  for (double tx = 0.0; tx <= 2.0; tx += 0.1) {
    const SE3 T(Eigen::Matrix3d::Identity(), Eigen::Vector3d(tx, 0, 0));
    Eigen::VectorXd r;
    std::vector<uint8_t> valid;
    EvaluateAlignment(*image, cam, pts, T, &r, nullptr, &valid);
    double max_inside = 0.0;
    for (int i = 0; i < r.size(); ++i)
      if (valid[i]) max_inside = std::max(max_inside, r[i]);
    EXPECT_LE(max_inside, kBlankResidual);
    for (int i = 0; i < r.size(); ++i)
      if (!valid[i]) {
        EXPECT_EQ(r[i], kBlankResidual);
      }
  }
}

// Blocks of 50 points with the per-point loss give the same cost, gradient
// and Jacobian as one block per point with the loss applied by Ceres.
TEST(AlignmentCost, BlocksWithPerPointLossEqualOneBlockPerPoint) {
  const PinholeCamera cam = testing::SimuCamera();
  const auto image = testing::MakeBlobImage(cam, 25, 5);
  std::mt19937 rng(21);
  const SE3 T = testing::RandomPose(&rng, 0.3, 0.2);
  // Some points outside the image too, and scales that put points on both
  // sides of each loss' knee.
  std::vector<Eigen::Vector3d> pts = testing::RandomVisiblePoints(cam, T, 230, 0.0, &rng);
  const SE3 T_ref_cur = T.inverse();
  for (int i = 0; i < 20; ++i) pts.push_back(T_ref_cur * Eigen::Vector3d(5.0 + i, 0.0, 1.0));
  for (const std::string& loss_name : LossNames()) {
    for (const std::string& pname : {std::string("se3"), std::string("cayley")}) {
      for (bool autodiff : {false, true}) {
        const auto loss = CreateLoss(loss_name, 40.0);
        const auto param = CreatePoseParameterization(pname);
        double x1[7], x50[7];
        param->FromPose(T, x1);
        param->FromPose(T, x50);
        ceres::Problem p1(AlignmentProblemOptions()), p50(AlignmentProblemOptions());
        AlignmentCostOptions o1, o50;
        o1.points_per_block = 1;
        o50.points_per_block = 50;
        o1.autodiff = o50.autodiff = autodiff;
        EXPECT_EQ(AddAlignmentResiduals(*image, cam, pts, *param, loss.get(), o1, x1, &p1), 250);
        EXPECT_EQ(AddAlignmentResiduals(*image, cam, pts, *param, loss.get(), o50, x50, &p50), 5);
        double c1, c50;
        std::vector<double> r1, r50, g1, g50;
        ceres::CRSMatrix J1, J50;
        ASSERT_TRUE(p1.Evaluate(ceres::Problem::EvaluateOptions(), &c1, &r1, &g1, &J1));
        ASSERT_TRUE(p50.Evaluate(ceres::Problem::EvaluateOptions(), &c50, &r50, &g50, &J50));
        EXPECT_NEAR(c1, c50, 1e-10 * c1) << loss_name;
        EXPECT_NEAR(c1, AlignmentCost(*image, cam, pts, T, loss.get()), 1e-10 * c1) << loss_name;
        ASSERT_EQ(r1.size(), r50.size());
        for (size_t i = 0; i < r1.size(); ++i) EXPECT_NEAR(r1[i], r50[i], 1e-9 * (1 + std::abs(r1[i])));
        ASSERT_EQ(g1.size(), 6u);
        for (int k = 0; k < 6; ++k)
          EXPECT_NEAR(g1[k], g50[k], 1e-9 * Eigen::Map<Eigen::VectorXd>(g1.data(), 6).norm());
        ASSERT_EQ(J1.values.size(), J50.values.size());
        for (size_t i = 0; i < J1.values.size(); ++i)
          EXPECT_NEAR(J1.values[i], J50.values[i], 1e-9 * (1 + std::abs(J1.values[i])));
      }
    }
  }
}

// The one sampler (TrackingImage::Sample, inlined Catmull-Rom) equals Ceres'
// BiCubicInterpolator on the same grid everywhere, including the clamped
// border band, with and without derivatives.
TEST(AlignmentCost, SamplerEqualsCeresBiCubicInterpolator) {
  const PinholeCamera cam = testing::SimuCamera();
  const auto image = testing::MakeBlobImage(cam, 25, 13);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-0.5, cam.width - 0.5), uy(-0.5, cam.height - 0.5);
  for (int i = 0; i < 20000; ++i) {
    const double x = i < 200 ? (i % 2 ? cam.width - 1.0 - 0.01 * i : 0.01 * i) : ux(rng);
    const double y = i < 200 ? 0.013 * i : uy(rng);
    double v0, gx0, gy0, v1, gx1, gy1, v2;
    image->SampleCeres(x, y, &v0, &gx0, &gy0);
    image->Sample(x, y, &v1, &gx1, &gy1);
    image->Sample(x, y, &v2, nullptr, nullptr);
    ASSERT_NEAR(v0, v1, 1e-10 * std::abs(v0)) << x << " " << y;
    ASSERT_EQ(v1, v2);
    ASSERT_NEAR(gx0, gx1, 1e-9 * (1 + std::abs(gx0))) << x << " " << y;
    ASSERT_NEAR(gy0, gy1, 1e-9 * (1 + std::abs(gy0))) << x << " " << y;
  }
}

// A non-finite pose gives blank residuals and zero Jacobians, never NaN.
TEST(AlignmentCost, NonFinitePoseGivesBlankResidualsNotNan) {
  const PinholeCamera cam = testing::SimuCamera();
  const auto image = testing::MakeBlobImage(cam, 25, 3);
  std::mt19937 rng(8);
  const std::vector<Eigen::Vector3d> pts = testing::RandomVisiblePoints(cam, SE3::Identity(), 20, 5.0, &rng);
  const auto param = CreatePoseParameterization("cayley");
  double x[6] = {0, 0, 0, std::nan(""), 0, 0};
  std::unique_ptr<ceres::CostFunction> cost(
      internal::CreateAnalyticAlignmentCost(*image, cam, pts.data(), 20, *param));
  const Eval e = EvaluateRaw(cost.get(), x, 6);
  EXPECT_TRUE(e.r.allFinite());
  EXPECT_TRUE(e.J.allFinite());
  EXPECT_EQ(e.r.minCoeff(), kBlankResidual);
  EXPECT_EQ(e.J.norm(), 0.0);
  Eigen::VectorXd r;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  std::vector<uint8_t> valid;
  EvaluateAlignment(*image, cam, pts, param->ToPose(x), &r, &J, &valid);
  EXPECT_EQ(r.minCoeff(), kBlankResidual);
  EXPECT_EQ(J.norm(), 0.0);
  EXPECT_THAT(valid, ::testing::Each(0));
}

TEST(AlignmentCost, OptionsCheck) {
  AlignmentCostOptions o;
  std::string why;
  EXPECT_TRUE(o.Check(&why));
  o.points_per_block = 0;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("points_per_block"));
}

}  // namespace
}  // namespace evtrack
