#include "costs/pose_parameterization.h"

#include <ceres/manifold_test_utils.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/status.h"
#include "tests/costs/synthetic_scene.h"

namespace evtrack {
namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class ParamTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { param_ = CreatePoseParameterization(GetParam()); }
  Eigen::VectorXd X(const SE3& T) const {
    Eigen::VectorXd x(param_->ambient_size());
    param_->FromPose(T, x.data());
    return x;
  }
  std::unique_ptr<PoseParameterization> param_;
};

double PoseDistance(const SE3& a, const SE3& b) {
  return (a.translation() - b.translation()).norm() + RotationAngle(a.rotation().transpose() * b.rotation());
}

TEST(PoseParameterizationFactory, NamesAndUnknownName) {
  EXPECT_THAT(PoseParameterizationNames(),
              ::testing::UnorderedElementsAre("se3", "so3xr3", "euler", "cayley"));
  for (const auto& n : PoseParameterizationNames()) {
    const auto p = CreatePoseParameterization(n);
    EXPECT_EQ(p->name(), n);
    EXPECT_EQ(p->manifold()->TangentSize(), 6);
    EXPECT_EQ(p->manifold()->AmbientSize(), p->ambient_size());
  }
  try {
    CreatePoseParameterization("quat");
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("quat"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("se3, so3xr3"));
  }
}

TEST_P(ParamTest, FromPoseToPoseRoundTrip) {
  std::mt19937 rng(1);
  for (int i = 0; i < 20; ++i) {
    const SE3 T = testing::RandomPose(&rng, 2.5, 1.0);
    const Eigen::VectorXd x = X(T);
    EXPECT_LT(PoseDistance(param_->ToPose(x.data()), T), 1e-12);
    Eigen::Vector3d p;
    param_->TransformPoint(x.data(), Eigen::Vector3d(0.3, -0.2, 1.5), &p, nullptr);
    EXPECT_LT((p - T * Eigen::Vector3d(0.3, -0.2, 1.5)).norm(), 1e-12);
  }
}

// Ceres' manifold invariants (Plus/Minus consistency, Jacobians vs numerical).
TEST_P(ParamTest, CeresManifoldInvariants) {
  using ceres::Vector;
  using namespace ceres;  // matchers of ceres/manifold_test_utils.h
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int i = 0; i < 10; ++i) {
    const SE3 T = testing::RandomPose(&rng, 1.2, 1.0);
    const Vector x = X(T);
    Vector delta(6);
    for (int k = 0; k < 6; ++k) delta[k] = 0.3 * uni(rng);
    Vector y(param_->ambient_size());
    ASSERT_TRUE(param_->manifold()->Plus(x.data(), delta.data(), y.data()));
    // A second, independent point near x (Plus(x, Minus(y, x)) = y needs y in
    // the chart of x: same quaternion hemisphere, no Euler wrap-around).
    for (int k = 0; k < 6; ++k) delta[k] = 0.2 * uni(rng);
    const ceres::Manifold& manifold = *param_->manifold();
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
  }
}

// The documented Plus(x, delta) of each parameterisation.
TEST_P(ParamTest, PlusFollowsDocumentedConvention) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-0.3, 0.3);
  for (int i = 0; i < 10; ++i) {
    const SE3 T = testing::RandomPose(&rng, 1.5, 1.0);
    const Eigen::VectorXd x = X(T);
    Vector6d d;
    for (int k = 0; k < 6; ++k) d[k] = uni(rng);
    Eigen::VectorXd xp(param_->ambient_size());
    ASSERT_TRUE(param_->manifold()->Plus(x.data(), d.data(), xp.data()));
    const SE3 got = param_->ToPose(xp.data());
    const Eigen::Vector3d a = d.head<3>(), b = d.tail<3>();
    SE3 expected;
    if (GetParam() == "se3") {
      expected = T * SE3::Exp(d);
    } else if (GetParam() == "so3xr3") {  // Ceres: left rotation by 2|dq|, additive t
      expected = SE3(ExpSO3(2.0 * a) * T.rotation(), T.translation() + b);
    } else if (GetParam() == "cayley") {
      expected = SE3(CayleyToRotation(a), b) * T;
    } else {
      expected = SE3(RpyToRotation(RotationToRpy(T.rotation()) + a), T.translation() + b);
    }
    EXPECT_LT(PoseDistance(got, expected), 1e-12) << GetParam();
  }
}

// dp/dx of TransformPoint against central differences in the ambient space.
TEST_P(ParamTest, TransformPointJacobianMatchesCentralDifferences) {
  std::mt19937 rng(4);
  const int A = param_->ambient_size();
  for (int i = 0; i < 10; ++i) {
    const SE3 T = testing::RandomPose(&rng, 1.5, 1.0);
    const Eigen::VectorXd x = X(T);
    const Eigen::Vector3d p_ref(0.4, -0.7, 2.0);
    Eigen::Vector3d p;
    RowMat J(3, A);
    param_->TransformPoint(x.data(), p_ref, &p, J.data());
    for (int k = 0; k < A; ++k) {
      const double h = 1e-6;
      Eigen::VectorXd xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      Eigen::Vector3d pp, pm;
      param_->TransformPoint(xp.data(), p_ref, &pp, nullptr);
      param_->TransformPoint(xm.data(), p_ref, &pm, nullptr);
      const Eigen::Vector3d fd = (pp - pm) / (2 * h);
      EXPECT_LT((J.col(k) - fd).norm(), 1e-6 * std::max(1.0, fd.norm())) << GetParam() << " k=" << k;
    }
  }
}

// J_ambient * CanonicalJacobian equals the derivative along Exp(xi) * T, and
// CanonicalJacobian is the derivative of x(Exp(xi) * T) itself.
TEST_P(ParamTest, CanonicalJacobianMatchesLeftPerturbation) {
  std::mt19937 rng(5);
  const int A = param_->ambient_size();
  for (int i = 0; i < 10; ++i) {
    const SE3 T = testing::RandomPose(&rng, 1.2, 1.0);
    const Eigen::VectorXd x = X(T);
    RowMat C(A, 6);
    param_->CanonicalJacobian(x.data(), C.data());
    const Eigen::Vector3d p_ref(-0.3, 0.5, 1.7);
    Eigen::Vector3d p;
    RowMat Jp(3, A);
    param_->TransformPoint(x.data(), p_ref, &p, Jp.data());
    const Eigen::Matrix<double, 3, 6> Jcanon = Jp * C;
    Eigen::Matrix<double, 3, 6> expected;
    expected << Eigen::Matrix3d::Identity(), -Hat(p);
    EXPECT_LT((Jcanon - expected).norm(), 1e-9) << GetParam();
    for (int k = 0; k < 6; ++k) {
      const double h = 1e-6;
      const Eigen::VectorXd xp = X(SE3::Exp(h * Vector6d::Unit(k)) * T);
      const Eigen::VectorXd xm = X(SE3::Exp(-h * Vector6d::Unit(k)) * T);
      const Eigen::VectorXd fd = (xp - xm) / (2 * h);
      EXPECT_LT((C.col(k) - fd).norm(), 1e-6 * std::max(1.0, fd.norm())) << GetParam() << " k=" << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllParameterizations, ParamTest,
                         ::testing::Values("se3", "so3xr3", "euler", "cayley"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace evtrack
