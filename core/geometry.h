#pragma once
// Rigid-body geometry. A pose `T_a_b` maps points from frame b to frame a:
// p_a = T_a_b * p_b = R_a_b p_b + t_a_b. Quaternions are Eigen (w,x,y,z
// internally; files use qx qy qz qw, TUM order).
//
// Tangent conventions:
//  * so(3): rotation vector phi (axis * angle, rad); Exp(phi) = Rodrigues.
//  * se(3): xi = [rho; phi] (translation part first, metres; then rotation,
//    rad), Exp(xi) = [Exp(phi), V(phi) rho; 0 1] (Sophus/Barfoot order).
//  * The CANONICAL 6-vector tangent of the tracker, used for reporting and
//    for the degeneracy metric, is a LEFT perturbation of T_cur_ref in the
//    current camera frame: T_cur_ref(xi) = Exp(xi) * T_cur_ref, xi = [rho; phi].
//    At xi = 0, d(T(xi) p)/d xi = [I3, -[p]x] with p = T_cur_ref * p_ref.
//  * Cayley: c in R^3, R(c) = ((1 - c'c) I + 2 [c]x + 2 c c') / (1 + c'c),
//    a rotation by 2 atan(|c|) about c/|c| (ESVO's parameterisation).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace evtrack {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d Hat(const Eigen::Vector3d& v);
Eigen::Vector3d Vee(const Eigen::Matrix3d& m);

// SO(3). The one implementation of exp / log / Jacobians in the program
// (the pose manifolds of costs/pose_parameterization.h and every factor call
// these). Left Jacobian: Exp(phi + d) = Exp(J_l(phi) d) Exp(phi) to first
// order; right Jacobian: Exp(phi + d) = Exp(phi) Exp(J_r(phi) d),
// J_r(phi) = J_l(-phi) = J_l(phi)^T.
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& phi);
// Unit quaternion of Exp(phi), continuous in phi (w >= 0 for |phi| <= pi).
Eigen::Quaterniond ExpSO3Quaternion(const Eigen::Vector3d& phi);
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);  // |phi| in [0, pi]
// Rotation vector of q (normalised first; the shortest rotation, |phi| <= pi).
Eigen::Vector3d LogSO3(Eigen::Quaterniond q);
Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& phi);
Eigen::Matrix3d LeftJacobianInvSO3(const Eigen::Vector3d& phi);
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi);
Eigen::Matrix3d RightJacobianInvSO3(const Eigen::Vector3d& phi);

// Cayley map and inverse (inverse is undefined at angle pi: returns large c).
Eigen::Matrix3d CayleyToRotation(const Eigen::Vector3d& c);
Eigen::Vector3d RotationToCayley(const Eigen::Matrix3d& R);

// Roll-pitch-yaw (Z-Y-X intrinsic): R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RpyToRotation(const Eigen::Vector3d& rpy);
Eigen::Vector3d RotationToRpy(const Eigen::Matrix3d& R);

class SE3 {
 public:
  SE3() : q_(Eigen::Quaterniond::Identity()), t_(Eigen::Vector3d::Zero()) {}
  SE3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : q_(q.normalized()), t_(t) {}
  SE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) : q_(Eigen::Quaterniond(R).normalized()), t_(t) {}
  static SE3 Identity() { return SE3(); }
  static SE3 FromMatrix(const Eigen::Matrix4d& T);

  static SE3 Exp(const Vector6d& xi);  // xi = [rho; phi]
  Vector6d Log() const;

  const Eigen::Quaterniond& quaternion() const { return q_; }
  Eigen::Matrix3d rotation() const { return q_.toRotationMatrix(); }
  const Eigen::Vector3d& translation() const { return t_; }
  Eigen::Vector3d& translation() { return t_; }
  void set_quaternion(const Eigen::Quaterniond& q) { q_ = q.normalized(); }
  Eigen::Matrix4d matrix() const;

  SE3 inverse() const;
  SE3 operator*(const SE3& o) const { return SE3(q_ * o.q_, q_ * o.t_ + t_); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q_ * p + t_; }

  // 6x6 adjoint for the [rho; phi] ordering: Exp(Ad * xi) = T Exp(xi) T^-1.
  Matrix6d Adjoint() const;

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d t_;
};

// SE(3) Jacobians for xi = [rho; phi] (Barfoot, "State Estimation for
// Robotics", 7.1.5, in this order): Exp(xi + d) = Exp(J_l(xi) d) Exp(xi) and
// Exp(xi + d) = Exp(xi) Exp(J_r(xi) d) to first order; J_r(xi) = J_l(-xi).
// J_l = [J_l(phi), Q(rho, phi); 0, J_l(phi)]. Log's derivatives follow:
// Log(Exp(d) T) = Log(T) + J_l^-1(Log T) d, Log(T Exp(d)) = Log(T) + J_r^-1 d.
Matrix6d LeftJacobianSE3(const Vector6d& xi);
Matrix6d LeftJacobianInvSE3(const Vector6d& xi);
Matrix6d RightJacobianSE3(const Vector6d& xi);
Matrix6d RightJacobianInvSE3(const Vector6d& xi);
// ad(xi) = [[phi]x, [rho]x; 0, [phi]x], the se(3) bracket [xi, xi'] =
// ad(xi) xi'; J_l(xi) = sum_n ad(xi)^n / (n + 1)! and Ad(Exp(xi)) = exp(ad(xi)).
Matrix6d AdjointAlgebraSE3(const Vector6d& xi);

// Interpolation: slerp on rotation, linear on translation; alpha in [0, 1].
SE3 Interpolate(const SE3& a, const SE3& b, double alpha);

// Rotation angle (rad) of R and distance between two poses.
double RotationAngle(const Eigen::Matrix3d& R);

}  // namespace evtrack
