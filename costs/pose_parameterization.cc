#include "costs/pose_parameterization.h"

#include <ceres/product_manifold.h>

#include <Eigen/LU>
#include <cmath>
#include <functional>
#include <map>

#include "core/status.h"

namespace evtrack {
namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// ---------------------------------------------------------------- rotations

// Unit-quaternion polynomial R = I + 2w[v]x + 2[v]x^2, q = (x, y, z, w).
void QuaternionRotation(const double* q, Eigen::Matrix3d* R, Eigen::Matrix3d* dR) {
  const Eigen::Vector3d v(q[0], q[1], q[2]);
  const double w = q[3];
  const Eigen::Matrix3d V = Hat(v);
  *R = Eigen::Matrix3d::Identity() + 2.0 * w * V + 2.0 * V * V;
  if (dR != nullptr) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d Ek = Hat(Eigen::Vector3d::Unit(k));
      dR[k] = 2.0 * w * Ek + 2.0 * (Ek * V + V * Ek);
    }
    dR[3] = 2.0 * V;
  }
}

// d q / d phi for q <- Exp(phi) (x) q at phi = 0 (4 x 3, rows x y z w).
void QuaternionLeftJacobian(const double* q, double* out) {
  const Eigen::Vector3d v(q[0], q[1], q[2]);
  const double w = q[3];
  Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> J(out);
  J.topRows<3>() = 0.5 * (w * Eigen::Matrix3d::Identity() - Hat(v));
  J.row(3) = -0.5 * v.transpose();
}

// For a 3-parameter rotation: d theta / d phi = E^-1, E_k = Vee(dR_k R^T).
void ThreeParamLeftJacobian(const Eigen::Matrix3d& R, const Eigen::Matrix3d* dR, double* out) {
  Eigen::Matrix3d E;
  for (int k = 0; k < 3; ++k) E.col(k) = Vee(dR[k] * R.transpose());
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{out} = E.inverse();
}

// ------------------------------------------------------------ se3 manifold

// Ambient [qx qy qz qw tx ty tz], tangent [rho; phi], Plus(x, d) = T * Exp(d).
class Se3Manifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    const Eigen::Map<const Eigen::Quaterniond> q(x);
    const Eigen::Map<const Eigen::Vector3d> t(x + 4);
    const Eigen::Map<const Eigen::Vector3d> rho(delta);
    const Eigen::Map<const Eigen::Vector3d> phi(delta + 3);
    const Eigen::Quaterniond qd = ExpSO3Quaternion(phi);
    Eigen::Map<Eigen::Quaterniond>{x_plus_delta} = q * qd;
    Eigen::Map<Eigen::Vector3d>{x_plus_delta + 4} =
        t + q.normalized().toRotationMatrix() * (LeftJacobianSO3(phi) * rho);
    return true;
  }

  bool PlusJacobian(const double* x, double* jacobian) const override {
    const Eigen::Map<const Eigen::Quaterniond> q(x);
    Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    // q' = q (x) (phi/2, 1): dq_v = 0.5 (w I + [v]x), dq_w = -0.5 v^T.
    J.block<3, 3>(0, 3) = 0.5 * (q.w() * Eigen::Matrix3d::Identity() + Hat(q.vec()));
    J.block<1, 3>(3, 3) = -0.5 * q.vec().transpose();
    J.block<3, 3>(4, 0) = q.normalized().toRotationMatrix();
    return true;
  }

  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    const Eigen::Quaterniond qx = Eigen::Map<const Eigen::Quaterniond>(x).normalized();
    const Eigen::Quaterniond qy = Eigen::Map<const Eigen::Quaterniond>(y).normalized();
    const Eigen::Vector3d phi = LogSO3(qx.conjugate() * qy);
    const Eigen::Vector3d t_rel = qx.conjugate() * (Eigen::Map<const Eigen::Vector3d>(y + 4) -
                                                    Eigen::Map<const Eigen::Vector3d>(x + 4));
    Eigen::Map<Eigen::Vector3d>{y_minus_x} = LeftJacobianInvSO3(phi) * t_rel;
    Eigen::Map<Eigen::Vector3d>{y_minus_x + 3} = phi;
    return true;
  }

  bool MinusJacobian(const double* x, double* jacobian) const override {
    const Eigen::Quaterniond q = Eigen::Map<const Eigen::Quaterniond>(x).normalized();
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    J.block<3, 3>(0, 4) = q.toRotationMatrix().transpose();
    // phi = 2 vec(q_x^* (x) q_y): d/dq_v = 2 (w I - [v]x), d/dq_w = -2 v.
    J.block<3, 3>(3, 0) = 2.0 * (q.w() * Eigen::Matrix3d::Identity() - Hat(q.vec()));
    J.block<3, 1>(3, 3) = -2.0 * q.vec();
    return true;
  }
};

// --------------------------------------------------------- cayley manifold

// Cayley vector of q_a (x) q_b for Cayley vectors a, b.
Eigen::Vector3d CayleyCompose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a + b + a.cross(b)) / (1.0 - a.dot(b));
}

// Ambient [c; t], tangent [dc; dt], Plus(x, d) = (Cayley(dc), dt) * T.
class CayleyManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 6; }
  int TangentSize() const override { return 6; }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    const Eigen::Map<const Eigen::Vector3d> c(x), t(x + 3), dc(delta), dt(delta + 3);
    const double den = 1.0 - dc.dot(c);
    if (!(std::abs(den) > 1e-12)) return false;  // composition reaches 180 degrees
    Eigen::Map<Eigen::Vector3d>{x_plus_delta} = CayleyCompose(dc, c);
    Eigen::Map<Eigen::Vector3d>{x_plus_delta + 3} = CayleyToRotation(dc) * t + dt;
    return true;
  }

  bool PlusJacobian(const double* x, double* jacobian) const override {
    const Eigen::Map<const Eigen::Vector3d> c(x), t(x + 3);
    Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    J.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity() - Hat(c) + c * c.transpose();
    J.block<3, 3>(3, 0) = -2.0 * Hat(t);
    J.block<3, 3>(3, 3).setIdentity();
    return true;
  }

  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    const Eigen::Map<const Eigen::Vector3d> cx(x), tx(x + 3), cy(y), ty(y + 3);
    const double den = 1.0 + cy.dot(cx);
    if (!(std::abs(den) > 1e-12)) return false;
    const Eigen::Vector3d c_rel = (cy - cx - cy.cross(cx)) / den;
    Eigen::Map<Eigen::Vector3d>{y_minus_x} = c_rel;
    Eigen::Map<Eigen::Vector3d>{y_minus_x + 3} = ty - CayleyToRotation(c_rel) * tx;
    return true;
  }

  bool MinusJacobian(const double* x, double* jacobian) const override {
    const Eigen::Map<const Eigen::Vector3d> c(x), t(x + 3);
    Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    const Eigen::Matrix3d A = (Eigen::Matrix3d::Identity() + Hat(c)) / (1.0 + c.squaredNorm());
    J.block<3, 3>(0, 0) = A;
    J.block<3, 3>(3, 0) = 2.0 * Hat(t) * A;
    J.block<3, 3>(3, 3).setIdentity();
    return true;
  }
};

// ---------------------------------------------------------- parameterisations

class QuaternionParam : public PoseParameterization {
 public:
  int ambient_size() const override { return 7; }
  void FromPose(const SE3& T, double* x) const override {
    Eigen::Map<Eigen::Quaterniond>{x} = T.quaternion();
    Eigen::Map<Eigen::Vector3d>{x + 4} = T.translation();
  }
  SE3 ToPose(const double* x) const override {
    return SE3(Eigen::Quaterniond(Eigen::Map<const Eigen::Quaterniond>(x)),
               Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(x + 4)));
  }
  void Rotation(const double* x, Eigen::Matrix3d* R, Eigen::Matrix3d* dR) const override {
    QuaternionRotation(x, R, dR);
  }

 protected:
  void RotationCanonicalJacobian(const double* x, double* out) const override {
    QuaternionLeftJacobian(x, out);
  }
};

class Se3Param final : public QuaternionParam {
 public:
  std::string name() const override { return "se3"; }
  ceres::Manifold* manifold() const override { return &manifold_; }

 private:
  mutable Se3Manifold manifold_;
};

class So3xR3Param final : public QuaternionParam {
 public:
  std::string name() const override { return "so3xr3"; }
  ceres::Manifold* manifold() const override { return &manifold_; }

 private:
  mutable ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>> manifold_;
};

class ThreeParamRotation : public PoseParameterization {
 public:
  int ambient_size() const override { return 6; }

 protected:
  void RotationCanonicalJacobian(const double* x, double* out) const override {
    Eigen::Matrix3d R, dR[3];
    Rotation(x, &R, dR);
    ThreeParamLeftJacobian(R, dR, out);
  }
};

class EulerParam final : public ThreeParamRotation {
 public:
  std::string name() const override { return "euler"; }
  ceres::Manifold* manifold() const override { return &manifold_; }
  void FromPose(const SE3& T, double* x) const override {
    Eigen::Map<Eigen::Vector3d>{x} = RotationToRpy(T.rotation());
    Eigen::Map<Eigen::Vector3d>{x + 3} = T.translation();
  }
  SE3 ToPose(const double* x) const override {
    return SE3(RpyToRotation(Eigen::Vector3d(x[0], x[1], x[2])), Eigen::Vector3d(x[3], x[4], x[5]));
  }
  void Rotation(const double* x, Eigen::Matrix3d* R, Eigen::Matrix3d* dR) const override {
    const Eigen::Matrix3d Rx = Eigen::AngleAxisd(x[0], Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(x[1], Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(x[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d RyRx = Ry * Rx;
    *R = Rz * RyRx;
    if (dR != nullptr) {
      dR[0] = Rz * Ry * Hat(Eigen::Vector3d::UnitX()) * Rx;
      dR[1] = Rz * Hat(Eigen::Vector3d::UnitY()) * RyRx;
      dR[2] = Hat(Eigen::Vector3d::UnitZ()) * (*R);
    }
  }

 private:
  mutable ceres::EuclideanManifold<6> manifold_;
};

class CayleyParam final : public ThreeParamRotation {
 public:
  std::string name() const override { return "cayley"; }
  ceres::Manifold* manifold() const override { return &manifold_; }
  void FromPose(const SE3& T, double* x) const override {
    Eigen::Map<Eigen::Vector3d>{x} = RotationToCayley(T.rotation());
    Eigen::Map<Eigen::Vector3d>{x + 3} = T.translation();
  }
  SE3 ToPose(const double* x) const override {
    return SE3(CayleyToRotation(Eigen::Vector3d(x[0], x[1], x[2])), Eigen::Vector3d(x[3], x[4], x[5]));
  }
  void Rotation(const double* x, Eigen::Matrix3d* R, Eigen::Matrix3d* dR) const override {
    const Eigen::Map<const Eigen::Vector3d> c(x);
    const double n2 = c.squaredNorm();
    *R = CayleyToRotation(c);
    if (dR != nullptr) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
        dR[k] = (-2.0 * c[k] * Eigen::Matrix3d::Identity() + 2.0 * Hat(e) +
                 2.0 * (e * c.transpose() + c * e.transpose()) - 2.0 * c[k] * (*R)) /
                (1.0 + n2);
      }
    }
  }

 private:
  mutable CayleyManifold manifold_;
};

using Factory = std::function<std::unique_ptr<PoseParameterization>()>;

// The one registry of parameterisations (adding one = one class + one line).
const std::map<std::string, Factory>& Registry() {
  static const std::map<std::string, Factory> registry = {
      {"se3", [] { return std::make_unique<Se3Param>(); }},
      {"so3xr3", [] { return std::make_unique<So3xR3Param>(); }},
      {"euler", [] { return std::make_unique<EulerParam>(); }},
      {"cayley", [] { return std::make_unique<CayleyParam>(); }},
  };
  return registry;
}

}  // namespace

void PoseParameterization::TransformPoint(const double* x, const Eigen::Vector3d& p_ref,
                                          Eigen::Vector3d* p_cur, double* dp_dx) const {
  const int rs = rotation_size();
  Eigen::Matrix3d R, dR[4];
  Rotation(x, &R, dp_dx != nullptr ? dR : nullptr);
  *p_cur = R * p_ref + Eigen::Map<const Eigen::Vector3d>(x + rs);
  if (dp_dx != nullptr) {
    const int A = ambient_size();
    Eigen::Map<RowMat> J(dp_dx, 3, A);
    J.setZero();
    for (int k = 0; k < rs; ++k) J.col(k) = dR[k] * p_ref;
    J.block(0, rs, 3, 3).setIdentity();
  }
}

void PoseParameterization::CanonicalJacobian(const double* x, double* dx_dxi) const {
  const int rs = rotation_size();
  const int A = ambient_size();
  Eigen::Map<RowMat> J(dx_dxi, A, 6);
  J.setZero();
  RowMat Jr(rs, 3);
  RotationCanonicalJacobian(x, Jr.data());
  J.block(0, 3, rs, 3) = Jr;
  // t <- Exp(phi) t + V rho: dt/drho = I, dt/dphi = -[t]x.
  const Eigen::Map<const Eigen::Vector3d> t(x + rs);
  J.block(rs, 0, 3, 3).setIdentity();
  J.block(rs, 3, 3, 3) = -Hat(t);
}

std::vector<std::string> PoseParameterizationNames() {
  std::vector<std::string> names;
  for (const auto& kv : Registry()) names.push_back(kv.first);
  return names;
}

std::unique_ptr<PoseParameterization> CreatePoseParameterization(const std::string& name) {
  const auto it = Registry().find(name);
  if (it == Registry().end()) {
    std::string valid;
    for (const auto& n : PoseParameterizationNames()) valid += (valid.empty() ? "" : ", ") + n;
    throw Error("unknown pose parameterisation '" + name + "' (valid: " + valid + ")");
  }
  return it->second();
}

}  // namespace evtrack
