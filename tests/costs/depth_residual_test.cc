#include "costs/depth_residual.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

namespace evtrack {
namespace {

constexpr int kW = 120, kH = 80;

double Texture(double x, double y) {
  return 127.5 + 55.0 * std::sin(0.31 * x + 0.17 * y) + 45.0 * std::cos(0.13 * x - 0.37 * y) +
         20.0 * std::sin(0.07 * x * 0.9 + 0.05 * y * y * 0.02);
}

// Left image = texture; right image = texture shifted by `disparity` (a point
// at left column u appears at u - disparity on the right).
std::unique_ptr<TrackingImage> Image(double shift) {
  std::vector<float> v(kW * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) v[y * kW + x] = static_cast<float>(Texture(x + shift, y));
  return std::make_unique<TrackingImage>(kW, kH, std::move(v), std::vector<uint8_t>(), 0);
}

PinholeCamera Cam() {
  PinholeCamera c;
  c.width = kW;
  c.height = kH;
  c.fx = c.fy = 100.0;
  c.cx = 60.0;
  c.cy = 40.0;
  return c;
}

TEST(DepthResidual, WarpAtIdentityShiftsTheRightPatchByTheDisparity) {
  auto L = Image(0), R = Image(10.0);
  const PinholeCamera cam = Cam();
  const double b = 0.2, rho = 0.4;  // f b rho = 8 px
  DepthResidual c(*L, *R, cam, b, SE3(), Eigen::Vector2d(50.3, 41.2), DepthResidualOptions());
  Eigen::Vector2d x1, x2, d1, d2;
  ASSERT_TRUE(c.Warp(rho, &x1, &x2, &d1, &d2));
  EXPECT_NEAR(x1.x(), 50.3, 1e-12);
  EXPECT_NEAR(x1.y(), 41.2, 1e-12);
  EXPECT_NEAR(x2.x(), 50.3 - 100.0 * b * rho, 1e-12);
  EXPECT_NEAR(x2.y(), 41.2, 1e-12);
  EXPECT_NEAR(d1.norm(), 0.0, 1e-12);  // same view: the left patch does not move
  EXPECT_NEAR(d2.x(), -100.0 * b, 1e-9);
  // Off the image: invalid, 255 everywhere, zero Jacobian.
  std::vector<double> r(c.size()), J(c.size());
  EXPECT_FALSE(c.Raw(3.0, r.data(), J.data()));
  for (int i = 0; i < c.size(); ++i) {
    EXPECT_EQ(r[i], 255.0);
    EXPECT_EQ(J[i], 0.0);
  }
}

// Raw samples each patch at once (TrackingImage::SamplePatch) inside the
// image and point by point at its borders: both agree with sampling every
// patch point with TrackingImage::Sample.
TEST(DepthResidual, RawEqualsPointwiseSamplingInsideAndAtTheBorder) {
  auto L = Image(0), R = Image(9.0);
  const PinholeCamera cam = Cam();
  const SE3 T_cur_view(ExpSO3(Eigen::Vector3d(0.0, 0.01, 0.0)), Eigen::Vector3d(0.01, 0.0, 0.0));
  const DepthResidualOptions o;
  const int hx = (o.patch_x - 1) / 2, hy = (o.patch_y - 1) / 2;
  // Patch centres: well inside, and one pixel from the top border (the 4x4
  // support of the top row leaves the image: the pointwise path).
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(55.4, 38.7), Eigen::Vector2d(60.3, hy + 0.4)}) {
    DepthResidual c(*L, *R, cam, 0.2, T_cur_view, x, o);
    const double rho = 0.43;
    Eigen::Vector2d x1, x2, d1, d2;
    ASSERT_TRUE(c.Warp(rho, &x1, &x2, &d1, &d2));
    std::vector<double> r(c.size()), J(c.size());
    ASSERT_TRUE(c.Raw(rho, r.data(), J.data()));
    int i = 0;
    for (int dy = -hy; dy <= hy; ++dy)
      for (int dx = -hx; dx <= hx; ++dx, ++i) {
        double a, ax, ay, b, bx, by;
        L->Sample(x1.x() + dx, x1.y() + dy, &a, &ax, &ay);
        R->Sample(x2.x() + dx, x2.y() + dy, &b, &bx, &by);
        EXPECT_NEAR(r[i], a - b, 1e-9) << i;
        EXPECT_NEAR(J[i], ax * d1.x() + ay * d1.y() - bx * d2.x() - by * d2.y(), 1e-9) << i;
      }
  }
}

TEST(DepthResidual, RawAndWeightedJacobiansMatchCentralDifferences) {
  auto L = Image(0), R = Image(9.0);
  const PinholeCamera cam = Cam();
  const SE3 T_cur_view(ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.015)), Eigen::Vector3d(0.01, -0.005, 0.02));
  DepthResidual c(*L, *R, cam, 0.2, T_cur_view, Eigen::Vector2d(55.4, 38.7), DepthResidualOptions());
  const int n = c.size();
  ASSERT_EQ(n, 105);
  std::vector<double> r(n), J(n), rp(n), rm(n);
  const double rho = 0.43, h = 1e-6;
  ASSERT_TRUE(c.Raw(rho, r.data(), J.data()));
  ASSERT_TRUE(c.Raw(rho + h, rp.data(), nullptr));
  ASSERT_TRUE(c.Raw(rho - h, rm.data(), nullptr));
  double jmax = 0;
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(J[i], (rp[i] - rm[i]) / (2 * h), 1e-4 * (1.0 + std::abs(J[i]))) << i;
    jmax = std::max(jmax, std::abs(J[i]));
  }
  EXPECT_GT(jmax, 10.0);  // the test means something
  // Weighted = sqrt(w) * raw with the Student-t weights of the raw residuals.
  std::vector<double> w(n), rw(n), Jw(n);
  StudentTScale2(r.data(), n, 2.1897, 16.6397, w.data());
  ASSERT_TRUE(c.Weighted(rho, rw.data(), Jw.data()));
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(rw[i], std::sqrt(w[i]) * r[i], 1e-9);
    EXPECT_NEAR(Jw[i], std::sqrt(w[i]) * J[i], 1e-9);
  }
  // Ceres sees the weighted residuals and Jacobian.
  const double x = rho;
  const double* params[] = {&x};
  std::vector<double> rc(n), Jc(n);
  double* jac[] = {Jc.data()};
  ASSERT_TRUE(c.Evaluate(params, rc.data(), jac));
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(rc[i], rw[i]);
    EXPECT_EQ(Jc[i], Jw[i]);
  }
}

TEST(DepthResidual, StudentTScaleOfEqualResidualsIsTheirSquare) {
  std::vector<double> r(105, 7.0), w(105);
  const double s2 = StudentTScale2(r.data(), 105, 2.1897, 16.6397, w.data());
  // Fixed point of s2 = r^2 (nu + 1) / (nu + r^2 / s2) is s2 = r^2.
  EXPECT_NEAR(s2, 49.0, 0.05 * 49.0);
  for (double wi : w) EXPECT_NEAR(wi, 1.0, 0.05);
  // All-zero residuals keep the initial scale.
  std::vector<double> z(105, 0.0);
  EXPECT_DOUBLE_EQ(StudentTScale2(z.data(), 105, 2.1897, 16.6397, nullptr), 16.6397 * 16.6397);
}

TEST(DepthResidual, CeresRecoversTheInverseDepthOfAShiftedPair) {
  const double b = 0.2, rho_true = 0.5731;  // disparity 11.462 px
  auto L = Image(0), R = Image(100.0 * b * rho_true);
  const PinholeCamera cam = Cam();
  auto* cost = new DepthResidual(*L, *R, cam, b, SE3(), Eigen::Vector2d(60.0, 40.0), DepthResidualOptions());
  double rho = 11.0 / (100.0 * b);
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, &rho);
  ceres::Solver::Options o;
  o.max_num_iterations = 20;
  ceres::Solver::Summary s;
  ceres::Solve(o, &problem, &s);
  EXPECT_NEAR(rho, rho_true, 1e-4) << s.BriefReport();
}

}  // namespace
}  // namespace evtrack
