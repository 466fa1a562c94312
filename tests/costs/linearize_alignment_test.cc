// LinearizeAlignment (the lean solver's normal equations) on the cases its
// vectorised loops treat apart: points outside the image or the mask, behind
// the camera, non-finite, on the border (Ceres' clamped interpolator) and
// inside; each loss kind (none, Ceres' HuberLoss inline, any other loss
// through its virtual Evaluate) against the Ceres problem of the same points.
#include <ceres/loss_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "costs/alignment_cost.h"
#include "costs/robust_loss.h"
#include "tests/costs/ceres_normal_equations.h"
#include "tests/costs/synthetic_scene.h"

namespace evtrack {
namespace {

// A loss that is not ceres::HuberLoss itself but evaluates one:
// LinearizeAlignment takes its virtual Evaluate (the path of every other
// loss).
class WrappedLoss final : public ceres::LossFunction {
 public:
  explicit WrappedLoss(const ceres::LossFunction& inner) : inner_(inner) {}
  void Evaluate(double s, double rho[3]) const override { inner_.Evaluate(s, rho); }

 private:
  const ceres::LossFunction& inner_;
};

struct MixedScene {
  PinholeCamera cam = testing::SimuCamera();
  std::unique_ptr<TrackingImage> image;
  std::vector<Eigen::Vector3d> pts;
  SE3 T = SE3(ExpSO3(Eigen::Vector3d(0.004, -0.003, 0.002)), Eigen::Vector3d(0.01, -0.005, 0.02));
  MixedScene() {
    std::vector<uint8_t> mask(static_cast<size_t>(cam.width) * cam.height, 1);
    std::mt19937 rng(5);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x)
        if (x < 12 || rng() % 9 == 0) mask[y * cam.width + x] = 0;  // a band and scattered holes
    image = testing::MakeBlobImage(cam, 25, 7, mask);
    const SE3 T_ref_cur = T.inverse();
    auto at_pixel = [&](double u, double v, double z) {
      return T_ref_cur * Eigen::Vector3d((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z);
    };
    std::uniform_real_distribution<double> uu(-3.0, cam.width + 2.0), vv(-3.0, cam.height + 2.0),
        edge(-0.7, 2.7), z(0.8, 3.0);
    for (int i = 0; i < 600; ++i) {  // anywhere, in and around the image
      const double d = z(rng);
      const double v = vv(rng);
      pts.push_back(at_pixel(uu(rng), v, d));
    }
    for (int i = 0; i < 200; ++i) {  // within 3 px of each border
      const double d = z(rng), e = edge(rng), f = uu(rng);
      switch (i % 4) {
        case 0:
          pts.push_back(at_pixel(e, std::abs(f) * cam.height / cam.width, d));
          break;
        case 1:
          pts.push_back(at_pixel(cam.width - 1 - e, std::abs(f) * cam.height / cam.width, d));
          break;
        case 2:
          pts.push_back(at_pixel(std::abs(f), e, d));
          break;
        default:
          pts.push_back(at_pixel(std::abs(f), cam.height - 1 - e, d));
          break;
      }
    }
    pts.push_back(T_ref_cur * Eigen::Vector3d(0.1, 0.1, -1.0));  // behind
    pts.push_back(T_ref_cur * Eigen::Vector3d(0.0, 0.0, 0.0));   // at the centre of projection
    pts.push_back(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0));
    pts.push_back(Eigen::Vector3d(0.0, std::numeric_limits<double>::infinity(), 1.0));
  }
};

TEST(LinearizeAlignment, EqualsTheCeresProblemOnBorderMaskAndInvalidPoints) {
  const MixedScene s;
  std::vector<uint8_t> valid;
  EvaluateAlignment(*s.image, s.cam, s.pts, s.T, nullptr, nullptr, &valid);
  int n_valid = 0, n_border = 0;
  for (size_t i = 0; i < s.pts.size(); ++i) {
    n_valid += valid[i];
    const Eigen::Vector3d p = s.T * s.pts[i];
    const double u = s.cam.fx * p.x() / p.z() + s.cam.cx, v = s.cam.fy * p.y() / p.z() + s.cam.cy;
    if (valid[i] && !s.image->IsInterior(static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v))))
      ++n_border;
  }
  ASSERT_GT(n_valid, 300);
  ASSERT_LT(n_valid, static_cast<int>(s.pts.size()) - 150);
  ASSERT_GT(n_border, 20);  // the border path is exercised
  for (const char* loss_name : {"none", "huber", "cauchy", "tukey"}) {
    for (const char* param_name : {"cayley", "se3"}) {
      const auto param = CreatePoseParameterization(param_name);
      const auto loss = CreateLoss(loss_name, std::string(loss_name) == "tukey" ? 250.0 : 80.0);
      std::vector<double> x(param->ambient_size());
      param->FromPose(s.T, x.data());
      const testing::CeresNormalEquations c =
          testing::CeresAlignmentNormalEquations(*s.image, s.cam, s.pts, *param, loss.get(), x);
      LinearizeOptions o;
      o.inlier_residual = 100.0;
      AlignmentNormalEquations ne;
      LinearizeAlignment(*s.image, s.cam, s.pts.data(), static_cast<int>(s.pts.size()), *param, loss.get(),
                         x.data(), o, &ne);
      const std::string what = std::string(loss_name) + " " + param_name;
      EXPECT_NEAR(ne.cost, c.cost, 1e-10 * c.cost) << what;
      const double scalar_cost = AlignmentCost(*s.image, s.cam, s.pts, s.T, loss.get());  // summed in order
      EXPECT_NEAR(ne.cost, scalar_cost, 1e-12 * scalar_cost) << what;
      ASSERT_GT(c.JtJ.norm(), 0.0) << what;
      EXPECT_LT((ne.JtJ - c.JtJ).norm(), 1e-9 * c.JtJ.norm()) << what;
      EXPECT_LT((ne.Jtr - c.g).norm(), 1e-9 * ne.Jtr.norm()) << what;
      EXPECT_EQ(ne.points_valid, n_valid) << what;
      Eigen::VectorXd r;
      EvaluateAlignment(*s.image, s.cam, s.pts, s.T, &r, nullptr, nullptr);
      int inliers = 0;
      for (size_t i = 0; i < s.pts.size(); ++i) inliers += valid[i] && std::abs(r[i]) <= 100.0 ? 1 : 0;
      EXPECT_EQ(ne.points_inlier, inliers) << what;
    }
  }
}

// Ceres' HuberLoss is evaluated inline (its formula transcribed); a loss of
// any other type through its virtual Evaluate. Both give the same bits, for
// Ceres' corrector and for ESVO's weighting, at scales that put the points on
// both sides of the kink.
TEST(LinearizeAlignment, InlineHuberEqualsTheVirtualCallBitForBit) {
  const MixedScene s;
  const auto param = CreatePoseParameterization("cayley");
  std::vector<double> x(6);
  param->FromPose(s.T, x.data());
  for (const double a : {0.37, 5.0, 50.0, 1000.0}) {
    const ceres::HuberLoss inline_loss(a);
    const WrappedLoss virtual_loss(inline_loss);
    for (const bool esvo : {false, true}) {
      LinearizeOptions o;
      o.esvo_weighting = esvo;
      o.canonical_batch_size = 300;
      AlignmentNormalEquations p, q;
      LinearizeAlignment(*s.image, s.cam, s.pts.data(), static_cast<int>(s.pts.size()), *param, &inline_loss,
                         x.data(), o, &p);
      LinearizeAlignment(*s.image, s.cam, s.pts.data(), static_cast<int>(s.pts.size()), *param, &virtual_loss,
                         x.data(), o, &q);
      EXPECT_EQ(p.cost, q.cost) << a << " " << esvo;
      EXPECT_EQ(p.JtJ, q.JtJ) << a << " " << esvo;
      EXPECT_EQ(p.Jtr, q.Jtr) << a << " " << esvo;
      ASSERT_EQ(p.H_canonical_batches.size(), q.H_canonical_batches.size());
      for (size_t b = 0; b < p.H_canonical_batches.size(); ++b)
        EXPECT_EQ(p.H_canonical_batches[b], q.H_canonical_batches[b]);
    }
  }
}

}  // namespace
}  // namespace evtrack
