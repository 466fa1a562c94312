#include "core/geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace evtrack {

constexpr double kPi = 3.14159265358979323846;

TEST(Geometry, ExpSO3MatchesAngleAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  for (double angle : {0.0, 1e-9, 1e-4, 0.5, 2.0, kPi - 1e-6}) {
    const Eigen::Matrix3d R = ExpSO3(axis * angle);
    const Eigen::Matrix3d Ref = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    EXPECT_LT((R - Ref).norm(), 1e-12) << angle;
  }
}

TEST(Geometry, LogSO3RoundTripsNearZeroAndPi) {
  const Eigen::Vector3d axis = Eigen::Vector3d(-0.3, 0.9, 0.2).normalized();
  for (double angle : {0.0, 1e-10, 1e-5, 1.0, 3.0, kPi - 1e-9}) {
    const Eigen::Vector3d phi = axis * angle;
    const Eigen::Vector3d back = LogSO3(ExpSO3(phi));
    EXPECT_LT((back - phi).norm(), 1e-7) << angle;
  }
  // Exactly pi: the axis is recovered up to sign.
  const Eigen::Vector3d back = LogSO3(ExpSO3(axis * kPi));
  EXPECT_NEAR(back.norm(), kPi, 1e-9);
  EXPECT_NEAR(std::abs(back.normalized().dot(axis)), 1.0, 1e-9);
}

TEST(Geometry, SE3ExpLogRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 50; ++i) {
    Vector6d xi;
    for (int k = 0; k < 6; ++k) xi[k] = u(rng);
    xi.tail<3>() *= 2.5;
    if (xi.tail<3>().norm() >= kPi) continue;
    const Vector6d back = SE3::Exp(xi).Log();
    EXPECT_LT((back - xi).norm(), 1e-9);
  }
  // Pure translation.
  Vector6d xi = Vector6d::Zero();
  xi.head<3>() << 1, 2, 3;
  EXPECT_LT((SE3::Exp(xi).translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
}

TEST(Geometry, SE3ExpMatchesMatrixExponentialSeries) {
  Vector6d xi;
  xi << 0.3, -0.2, 0.5, 0.4, -0.1, 0.7;
  Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = Hat(xi.tail<3>());
  X.topRightCorner<3, 1>() = xi.head<3>();
  Eigen::Matrix4d E = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
  for (int k = 1; k < 30; ++k) {
    term = term * X / k;
    E += term;
  }
  EXPECT_LT((SE3::Exp(xi).matrix() - E).norm(), 1e-12);
}

TEST(Geometry, ComposeInverseAndAdjoint) {
  Vector6d a, b;
  a << 0.1, 0.2, 0.3, 0.3, -0.2, 0.1;
  b << -0.5, 0.1, 0.0, -0.1, 0.4, 0.2;
  const SE3 A = SE3::Exp(a), B = SE3::Exp(b);
  EXPECT_LT(((A * B).matrix() - A.matrix() * B.matrix()).norm(), 1e-12);
  EXPECT_LT(((A * A.inverse()).matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  const Eigen::Vector3d p(1, -2, 3);
  EXPECT_LT(((A * B) * p - A * (B * p)).norm(), 1e-12);
  // Adjoint: A Exp(b) A^-1 = Exp(Ad_A b)
  const SE3 lhs = A * SE3::Exp(b) * A.inverse();
  const SE3 rhs = SE3::Exp(A.Adjoint() * b);
  EXPECT_LT((lhs.matrix() - rhs.matrix()).norm(), 1e-12);
}

TEST(Geometry, CayleyRoundTripAndAngle) {
  const Eigen::Vector3d c(0.1, -0.2, 0.3);
  const Eigen::Matrix3d R = CayleyToRotation(c);
  EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(RotationAngle(R), 2 * std::atan(c.norm()), 1e-12);
  EXPECT_LT((RotationToCayley(R) - c).norm(), 1e-12);
  // Closed form: Cayley = tan(theta/2) * axis.
  const Eigen::Vector3d axis = c.normalized();
  EXPECT_LT((CayleyToRotation(std::tan(0.35) * axis) - ExpSO3(0.7 * axis)).norm(), 1e-12);
  EXPECT_LT(CayleyToRotation(Eigen::Vector3d::Zero()).isIdentity(1e-15) ? 0 : 1, 1);
}

TEST(Geometry, RpyRoundTripAndQuaternion) {
  const Eigen::Vector3d rpy(0.1, -0.4, 2.0);
  EXPECT_LT((RotationToRpy(RpyToRotation(rpy)) - rpy).norm(), 1e-12);
  const Eigen::Matrix3d R = RpyToRotation(rpy);
  const SE3 T(R, Eigen::Vector3d(1, 2, 3));
  EXPECT_LT((T.rotation() - R).norm(), 1e-12);
  EXPECT_NEAR(T.quaternion().norm(), 1.0, 1e-15);
  // Rz(yaw) applied last: the x axis maps to (cos y cos p, sin y cos p, -sin p).
  const Eigen::Vector3d ex = R * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(ex.z(), -std::sin(rpy.y()), 1e-12);
}

TEST(Geometry, InterpolateHalfway) {
  const SE3 a = SE3::Identity();
  const SE3 b(ExpSO3(Eigen::Vector3d(0, 0, 1.0)), Eigen::Vector3d(2, 0, 0));
  const SE3 m = Interpolate(a, b, 0.5);
  EXPECT_NEAR(RotationAngle(m.rotation()), 0.5, 1e-12);
  EXPECT_LT((m.translation() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
}

}  // namespace evtrack
