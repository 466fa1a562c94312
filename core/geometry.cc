#include "core/geometry.h"

#include <cmath>

namespace evtrack {

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) { return Eigen::Vector3d(m(2, 1), m(0, 2), m(1, 0)); }

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const Eigen::Matrix3d K = Hat(phi);
  if (theta2 < 1e-12) {
    return Eigen::Matrix3d::Identity() + K + 0.5 * K * K;
  }
  const double theta = std::sqrt(theta2);
  return Eigen::Matrix3d::Identity() + (std::sin(theta) / theta) * K +
         ((1 - std::cos(theta)) / theta2) * K * K;
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) {
  // Through the quaternion: robust near 0 and near pi.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // first order, exact enough near 0
  const double theta = 2.0 * std::atan2(s, q.w());
  return (theta / s) * v;
}

Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const Eigen::Matrix3d K = Hat(phi);
  if (theta2 < 1e-10) return Eigen::Matrix3d::Identity() + 0.5 * K + K * K / 6.0;
  const double theta = std::sqrt(theta2);
  return Eigen::Matrix3d::Identity() + ((1 - std::cos(theta)) / theta2) * K +
         ((theta - std::sin(theta)) / (theta2 * theta)) * K * K;
}

Eigen::Matrix3d LeftJacobianInvSO3(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const Eigen::Matrix3d K = Hat(phi);
  if (theta2 < 1e-10) return Eigen::Matrix3d::Identity() - 0.5 * K + K * K / 12.0;
  const double theta = std::sqrt(theta2);
  const double half = 0.5 * theta;
  const double c = (1.0 / theta2) * (1.0 - half * std::cos(half) / std::sin(half));
  return Eigen::Matrix3d::Identity() - 0.5 * K + c * K * K;
}

Eigen::Matrix3d CayleyToRotation(const Eigen::Vector3d& c) {
  const double n2 = c.squaredNorm();
  return ((1.0 - n2) * Eigen::Matrix3d::Identity() + 2.0 * Hat(c) + 2.0 * c * c.transpose()) / (1.0 + n2);
}

Eigen::Vector3d RotationToCayley(const Eigen::Matrix3d& R) {
  // c = q.vec() / q.w() (the Cayley vector is tan(theta/2) * axis).
  Eigen::Quaterniond q(R);
  q.normalize();
  if (std::abs(q.w()) < 1e-15) return q.vec() * 1e15;
  return q.vec() / q.w();
}

Eigen::Matrix3d RpyToRotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RotationToRpy(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
  double roll, yaw;
  if (std::abs(std::cos(pitch)) > 1e-9) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: put everything in yaw
    roll = 0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return Eigen::Vector3d(roll, pitch, yaw);
}

SE3 SE3::FromMatrix(const Eigen::Matrix4d& T) {
  return SE3(Eigen::Matrix3d(T.topLeftCorner<3, 3>()), Eigen::Vector3d(T.topRightCorner<3, 1>()));
}

SE3 SE3::Exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return SE3(ExpSO3(phi), LeftJacobianSO3(phi) * rho);
}

Vector6d SE3::Log() const {
  Vector6d xi;
  const Eigen::Vector3d phi = LogSO3(rotation());
  xi.head<3>() = LeftJacobianInvSO3(phi) * t_;
  xi.tail<3>() = phi;
  return xi;
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = rotation();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

SE3 SE3::inverse() const {
  const Eigen::Quaterniond qi = q_.conjugate();
  return SE3(qi, -(qi * t_));
}

Matrix6d SE3::Adjoint() const {
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d R = rotation();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = Hat(t_) * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

SE3 Interpolate(const SE3& a, const SE3& b, double alpha) {
  return SE3(a.quaternion().slerp(alpha, b.quaternion()),
             (1 - alpha) * a.translation() + alpha * b.translation());
}

double RotationAngle(const Eigen::Matrix3d& R) { return LogSO3(R).norm(); }

}  // namespace evtrack
