#include "core/geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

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

namespace evtrack {
namespace {

// sum_n (sign ad)^n / (n + 1)!: the defining series of the SE(3) left
// (sign +1) Jacobian.
Matrix6d JacobianSeries(const Vector6d& xi) {
  const Matrix6d ad = AdjointAlgebraSE3(xi);
  Matrix6d sum = Matrix6d::Identity(), term = Matrix6d::Identity();
  for (int n = 1; n < 40; ++n) {
    term = term * ad / (n + 1);
    sum += term;
  }
  return sum;
}

std::vector<Vector6d> TestTwists() {
  std::vector<Vector6d> out;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  // Rotation angles across the series switch (1e-2) and up to 2.5 rad.
  for (double angle : {0.0, 1e-9, 1e-5, 5e-3, 0.0099, 0.0101, 0.3, 1.2, 2.5}) {
    Vector6d xi;
    for (int k = 0; k < 6; ++k) xi[k] = u(rng);
    if (xi.tail<3>().norm() > 0) xi.tail<3>() *= angle / xi.tail<3>().norm();
    out.push_back(xi);
  }
  return out;
}

TEST(GeometrySE3, QuaternionExpLogMatchTheMatrixForms) {
  for (const Vector6d& xi : TestTwists()) {
    const Eigen::Vector3d phi = xi.tail<3>();
    EXPECT_LT((ExpSO3Quaternion(phi).toRotationMatrix() - ExpSO3(phi)).norm(), 1e-14);
    EXPECT_GE(ExpSO3Quaternion(phi).w(), 0.0);
    EXPECT_LT((LogSO3(ExpSO3Quaternion(phi)) - phi).norm(), 1e-12) << phi.norm();
    // The sign of q does not matter.
    Eigen::Quaterniond neg = ExpSO3Quaternion(phi);
    neg.coeffs() *= -1.0;
    EXPECT_LT((LogSO3(neg) - phi).norm(), 1e-12);
  }
}

TEST(GeometrySE3, SO3JacobiansAreTransposesAndInverses) {
  for (const Vector6d& xi : TestTwists()) {
    const Eigen::Vector3d phi = xi.tail<3>();
    EXPECT_LT((RightJacobianSO3(phi) - LeftJacobianSO3(phi).transpose()).norm(), 1e-14);
    EXPECT_LT((RightJacobianSO3(phi) * RightJacobianInvSO3(phi) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_LT((LeftJacobianSO3(phi) * LeftJacobianInvSO3(phi) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
}

TEST(GeometrySE3, LeftJacobianMatchesItsSeriesAndInverse) {
  for (const Vector6d& xi : TestTwists()) {
    const Matrix6d J = LeftJacobianSE3(xi);
    EXPECT_LT((J - JacobianSeries(xi)).norm(), 1e-12) << xi.transpose();
    EXPECT_LT((RightJacobianSE3(xi) - JacobianSeries(-xi)).norm(), 1e-12);
    EXPECT_LT((J * LeftJacobianInvSE3(xi) - Matrix6d::Identity()).norm(), 1e-11);
    EXPECT_LT((RightJacobianSE3(xi) * RightJacobianInvSE3(xi) - Matrix6d::Identity()).norm(), 1e-11);
    // J_l = Ad(Exp(xi)) J_r.
    EXPECT_LT((J - SE3::Exp(xi).Adjoint() * RightJacobianSE3(xi)).norm(), 1e-11);
  }
}

// Exp(xi + d) against Exp(J_l d) Exp(xi) and Exp(xi) Exp(J_r d), and Log's
// derivatives, by central differences.
TEST(GeometrySE3, JacobiansAgainstCentralDifferences) {
  const double h = 1e-6;
  for (const Vector6d& xi : TestTwists()) {
    const SE3 T = SE3::Exp(xi);
    Matrix6d dl, dr, dlog_l, dlog_r;
    for (int k = 0; k < 6; ++k) {
      const Vector6d e = h * Vector6d::Unit(k);
      // Left: Log(Exp(xi + e) Exp(xi)^-1) / h.
      dl.col(k) = ((SE3::Exp(xi + e) * T.inverse()).Log() - (SE3::Exp(xi - e) * T.inverse()).Log()) / (2 * h);
      dr.col(k) = ((T.inverse() * SE3::Exp(xi + e)).Log() - (T.inverse() * SE3::Exp(xi - e)).Log()) / (2 * h);
      dlog_l.col(k) = ((SE3::Exp(e) * T).Log() - (SE3::Exp(-e) * T).Log()) / (2 * h);
      dlog_r.col(k) = ((T * SE3::Exp(e)).Log() - (T * SE3::Exp(-e)).Log()) / (2 * h);
    }
    EXPECT_LT((dl - LeftJacobianSE3(xi)).norm(), 1e-8) << xi.transpose();
    EXPECT_LT((dr - RightJacobianSE3(xi)).norm(), 1e-8) << xi.transpose();
    EXPECT_LT((dlog_l - LeftJacobianInvSE3(xi)).norm(), 1e-8) << xi.transpose();
    EXPECT_LT((dlog_r - RightJacobianInvSE3(xi)).norm(), 1e-8) << xi.transpose();
  }
}

TEST(GeometrySE3, AdjointIsTheExponentialOfTheAlgebraAdjoint) {
  for (const Vector6d& xi : TestTwists()) {
    const Matrix6d ad = AdjointAlgebraSE3(xi);
    Matrix6d E = Matrix6d::Identity(), term = Matrix6d::Identity();
    for (int n = 1; n < 40; ++n) {
      term = term * ad / n;
      E += term;
    }
    EXPECT_LT((SE3::Exp(xi).Adjoint() - E).norm(), 1e-11) << xi.transpose();
  }
}

}  // namespace
}  // namespace evtrack
