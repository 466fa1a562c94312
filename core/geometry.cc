#include "core/geometry.h"

#include <cmath>

namespace evtrack {

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) { return Eigen::Vector3d(m(2, 1), m(0, 2), m(1, 0)); }

namespace {

// sin(x) / x and (1 - cos t) / t^2 = 0.5 (sin(t/2) / (t/2))^2, without the
// cancellation of 1 - cos t at small angles.
double Sinc(double x) { return std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }
double OneMinusCosOverT2(double t) {
  const double s = Sinc(0.5 * t);
  return 0.5 * s * s;
}
// (t - sin t) / t^3, series below t = 1e-2 (the closed form cancels).
double TMinusSinOverT3(double t2) {
  if (t2 < 1e-4) return 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  const double t = std::sqrt(t2);
  return (t - std::sin(t)) / (t2 * t);
}

}  // namespace

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d K = Hat(phi);
  return Eigen::Matrix3d::Identity() + Sinc(theta) * K + OneMinusCosOverT2(theta) * K * K;
}

Eigen::Quaterniond ExpSO3Quaternion(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const double half = 0.5 * theta;
  const double k = theta < 1e-8 ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  return Eigen::Quaterniond(std::cos(half), k * phi.x(), k * phi.y(), k * phi.z());
}

Eigen::Vector3d LogSO3(Eigen::Quaterniond q) {
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-10) return (2.0 / q.w()) * v;  // 2 atan2(s, w) / s = 2 / w + O(s^2)
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

// Through the quaternion: robust near 0 and near pi.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) { return LogSO3(Eigen::Quaterniond(R)); }

Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const Eigen::Matrix3d K = Hat(phi);
  return Eigen::Matrix3d::Identity() + OneMinusCosOverT2(std::sqrt(theta2)) * K +
         TMinusSinOverT3(theta2) * K * K;
}

Eigen::Matrix3d LeftJacobianInvSO3(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const Eigen::Matrix3d K = Hat(phi);
  // (1 - (t/2) cot(t/2)) / t^2, series below t = 1e-2.
  double c;
  if (theta2 < 1e-4) {
    c = 1.0 / 12.0 + theta2 / 720.0 + theta2 * theta2 / 30240.0;
  } else {
    const double half = 0.5 * std::sqrt(theta2);
    c = (1.0 - half * std::cos(half) / std::sin(half)) / theta2;
  }
  return Eigen::Matrix3d::Identity() - 0.5 * K + c * K * K;
}

Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi) { return LeftJacobianSO3(-phi); }

Eigen::Matrix3d RightJacobianInvSO3(const Eigen::Vector3d& phi) { return LeftJacobianInvSO3(-phi); }

namespace {

// Q(rho, phi) of the SE(3) left Jacobian (Barfoot 7.86); series below
// |phi| = 1e-2 where the closed-form coefficients cancel.
Eigen::Matrix3d SE3LeftJacobianQ(const Eigen::Vector3d& rho, const Eigen::Vector3d& phi) {
  const Eigen::Matrix3d P = Hat(phi), Rh = Hat(rho);
  const Eigen::Matrix3d PR = P * Rh, RP = Rh * P, PRP = PR * P;
  const double t2 = phi.squaredNorm();
  double c1, c2, c3;
  if (t2 < 1e-4) {
    c1 = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
    c2 = 1.0 / 24.0 - t2 / 720.0 + t2 * t2 / 40320.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0 + t2 * t2 / 120960.0;
  } else {
    const double t = std::sqrt(t2), s = std::sin(t), c = std::cos(t);
    c1 = (t - s) / (t2 * t);
    c2 = (t2 + 2.0 * c - 2.0) / (2.0 * t2 * t2);
    c3 = (2.0 * t - 3.0 * s + t * c) / (2.0 * t2 * t2 * t);
  }
  return 0.5 * Rh + c1 * (PR + RP + PRP) + c2 * (P * PR + RP * P - 3.0 * PRP) + c3 * (PRP * P + P * PRP);
}

}  // namespace

Matrix6d LeftJacobianSE3(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>(), phi = xi.tail<3>();
  Matrix6d J = Matrix6d::Zero();
  const Eigen::Matrix3d Jr = LeftJacobianSO3(phi);
  J.topLeftCorner<3, 3>() = Jr;
  J.bottomRightCorner<3, 3>() = Jr;
  J.topRightCorner<3, 3>() = SE3LeftJacobianQ(rho, phi);
  return J;
}

Matrix6d LeftJacobianInvSE3(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>(), phi = xi.tail<3>();
  Matrix6d J = Matrix6d::Zero();
  const Eigen::Matrix3d Ji = LeftJacobianInvSO3(phi);
  J.topLeftCorner<3, 3>() = Ji;
  J.bottomRightCorner<3, 3>() = Ji;
  J.topRightCorner<3, 3>() = -Ji * SE3LeftJacobianQ(rho, phi) * Ji;
  return J;
}

Matrix6d RightJacobianSE3(const Vector6d& xi) { return LeftJacobianSE3(-xi); }

Matrix6d RightJacobianInvSE3(const Vector6d& xi) { return LeftJacobianInvSE3(-xi); }

Matrix6d AdjointAlgebraSE3(const Vector6d& xi) {
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d P = Hat(xi.tail<3>());
  A.topLeftCorner<3, 3>() = P;
  A.topRightCorner<3, 3>() = Hat(xi.head<3>());
  A.bottomRightCorner<3, 3>() = P;
  return A;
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
