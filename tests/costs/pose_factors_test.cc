// The window factors (costs/pose_factors.h, costs/marginal_prior.h): residual
// values, and every Jacobian against an autodiff twin and central
// differences, on every pose parameterisation, in the manifold's tangent
// (the Jacobian Ceres uses: J_ambient * PlusJacobian).
#include "costs/pose_factors.h"

#include <ceres/dynamic_autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "costs/marginal_prior.h"

namespace evtrack {
namespace {

using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// ---- autodiff twin: poses from ambient x for each parameterisation, SE(3) log.
template <class T>
struct PoseT {
  Eigen::Quaternion<T> q;
  Eigen::Matrix<T, 3, 1> t;
};

template <class T>
PoseT<T> ToPoseT(const std::string& name, const T* x) {
  PoseT<T> p;
  if (name == "se3" || name == "so3xr3") {
    p.q = Eigen::Quaternion<T>(x[3], x[0], x[1], x[2]);
    p.q.normalize();
    p.t << x[4], x[5], x[6];
  } else if (name == "cayley") {  // c = tan(theta / 2) axis: q = (1, c) / sqrt(1 + |c|^2)
    const T n = sqrt(T(1) + x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    p.q = Eigen::Quaternion<T>(T(1) / n, x[0] / n, x[1] / n, x[2] / n);
    p.t << x[3], x[4], x[5];
  } else {  // euler: R = Rz(yaw) Ry(pitch) Rx(roll)
    auto axis = [](const T& a, int k) {
      Eigen::Matrix<T, 3, 1> v = Eigen::Matrix<T, 3, 1>::Zero();
      v[k] = sin(a / T(2));
      return Eigen::Quaternion<T>(cos(a / T(2)), v[0], v[1], v[2]);
    };
    p.q = axis(x[2], 2) * axis(x[1], 1) * axis(x[0], 0);
    p.t << x[3], x[4], x[5];
  }
  return p;
}

template <class T>
PoseT<T> Mul(const PoseT<T>& a, const PoseT<T>& b) {
  return {a.q * b.q, a.q * b.t + a.t};
}
template <class T>
PoseT<T> Inv(const PoseT<T>& a) {
  const Eigen::Quaternion<T> qi = a.q.conjugate();
  return {qi, -(qi * a.t)};
}
template <class T>
PoseT<T> Const(const SE3& T0) {
  return {T0.quaternion().cast<T>(), T0.translation().cast<T>()};
}

// [rho; phi] = Log; rotations here are never near 0 or pi (test poses).
template <class T>
Eigen::Matrix<T, 6, 1> LogT(const PoseT<T>& p) {
  Eigen::Quaternion<T> q = p.q;
  if (q.w() < T(0)) q.coeffs() *= T(-1);
  const Eigen::Matrix<T, 3, 1> v = q.vec();
  const T s = v.norm();
  const T theta = T(2) * atan2(s, q.w());
  const Eigen::Matrix<T, 3, 1> phi = (theta / s) * v;
  Eigen::Matrix<T, 3, 3> P;
  P << T(0), -phi[2], phi[1], phi[2], T(0), -phi[0], -phi[1], phi[0], T(0);
  const T c = (T(1) - theta * sin(theta) / (T(2) * (T(1) - cos(theta)))) / (theta * theta);
  const Eigen::Matrix<T, 3, 3> Jinv = Eigen::Matrix<T, 3, 3>::Identity() - T(0.5) * P + c * P * P;
  Eigen::Matrix<T, 6, 1> xi;
  xi.template head<3>() = Jinv * p.t;
  xi.template tail<3>() = phi;
  return xi;
}

struct CvTwin {
  std::string name;
  double dt_a, dt_b;
  Vector6d sq;
  template <class T>
  bool operator()(T const* const* x, T* r) const {
    const PoseT<T> a = ToPoseT(name, x[0]), c = ToPoseT(name, x[1]), n = ToPoseT(name, x[2]);
    const Eigen::Matrix<T, 6, 1> e = LogT(Mul(c, Inv(n))) / T(dt_b) - LogT(Mul(a, Inv(c))) / T(dt_a);
    for (int k = 0; k < 6; ++k) r[k] = T(sq[k]) * e[k];
    return true;
  }
};

struct PosePriorTwin {
  std::string name;
  SE3 T_prior;
  Vector6d sq;
  template <class T>
  bool operator()(T const* const* x, T* r) const {
    const Eigen::Matrix<T, 6, 1> e = LogT(Mul(ToPoseT(name, x[0]), Inv(Const<T>(T_prior))));
    for (int k = 0; k < 6; ++k) r[k] = T(sq[k]) * e[k];
    return true;
  }
};

struct MarginalTwin {
  std::string name;
  LinearPrior prior;
  template <class T>
  bool operator()(T const* const* x, T* r) const {
    Eigen::Matrix<T, Eigen::Dynamic, 1> d(prior.R.cols());
    for (size_t i = 0; i < prior.blocks.size(); ++i)
      d.template segment<6>(6 * i) = LogT(Mul(ToPoseT(name, x[i]), Inv(Const<T>(prior.blocks[i].T_bar))));
    const Eigen::Matrix<T, Eigen::Dynamic, 1> out = prior.R.cast<T>() * d + prior.e0.cast<T>();
    for (int k = 0; k < out.size(); ++k) r[k] = out[k];
    return true;
  }
};

SE3 RandomPose(std::mt19937* rng, double rot, double trans) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d axis = Eigen::Vector3d(u(*rng), u(*rng), u(*rng)).normalized();
  return SE3(ExpSO3(axis * rot * (0.5 + 0.5 * std::abs(u(*rng)))),
             trans * Eigen::Vector3d(u(*rng), u(*rng), u(*rng)));
}

// Tangent Jacobians (rows x 6 per block) of `cost` at blocks xs: analytic,
// by autodiff of `twin`, and by central differences along the manifold.
void CompareJacobians(const ceres::CostFunction& cost, const ceres::CostFunction& twin,
                      const PoseParameterization& param, std::vector<std::vector<double>> xs, double tol_ad,
                      double tol_cd) {
  const int rows = cost.num_residuals();
  const int A = param.ambient_size();
  const int nb = static_cast<int>(xs.size());
  std::vector<const double*> ptrs;
  for (auto& x : xs) ptrs.push_back(x.data());
  std::vector<RowMatX> Ja(nb, RowMatX(rows, A)), Jt(nb, RowMatX(rows, A));
  std::vector<double*> ja, jt;
  for (int i = 0; i < nb; ++i) {
    ja.push_back(Ja[i].data());
    jt.push_back(Jt[i].data());
  }
  Eigen::VectorXd r(rows), r_twin(rows);
  ASSERT_TRUE(cost.Evaluate(ptrs.data(), r.data(), ja.data()));
  ASSERT_TRUE(twin.Evaluate(ptrs.data(), r_twin.data(), jt.data()));
  EXPECT_LT((r - r_twin).norm(), 1e-9 * (1 + r.norm()));
  const double h = 1e-6;
  for (int i = 0; i < nb; ++i) {
    RowMatX P(A, 6);
    ASSERT_TRUE(param.manifold()->PlusJacobian(xs[i].data(), P.data()));
    const Eigen::MatrixXd tan = Ja[i] * P, tan_ad = Jt[i] * P;
    Eigen::MatrixXd tan_cd(rows, 6);
    for (int k = 0; k < 6; ++k) {
      std::vector<double> xp(A), xm(A);
      double d[6] = {0, 0, 0, 0, 0, 0};
      d[k] = h;
      param.manifold()->Plus(xs[i].data(), d, xp.data());
      d[k] = -h;
      param.manifold()->Plus(xs[i].data(), d, xm.data());
      std::vector<const double*> pp = ptrs, pm = ptrs;
      pp[i] = xp.data();
      pm[i] = xm.data();
      Eigen::VectorXd rp(rows), rm(rows);
      ASSERT_TRUE(cost.Evaluate(pp.data(), rp.data(), nullptr));
      ASSERT_TRUE(cost.Evaluate(pm.data(), rm.data(), nullptr));
      tan_cd.col(k) = (rp - rm) / (2 * h);
    }
    const double scale = 1 + tan.norm();
    EXPECT_LT((tan - tan_ad).norm(), tol_ad * scale) << param.name() << " block " << i << "\n"
                                                     << tan << "\n\n"
                                                     << tan_ad;
    EXPECT_LT((tan - tan_cd).norm(), tol_cd * scale) << param.name() << " block " << i;
  }
}

std::vector<double> Ambient(const PoseParameterization& p, const SE3& T) {
  std::vector<double> x(p.ambient_size());
  p.FromPose(T, x.data());
  return x;
}

class PoseFactors : public ::testing::TestWithParam<std::string> {};

TEST_P(PoseFactors, ConstantVelocityPriorJacobians) {
  const auto param = CreatePoseParameterization(GetParam());
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const SE3 T0 = RandomPose(&rng, 0.8, 2.0);
    const SE3 T1 = RandomPose(&rng, 0.2, 0.1) * T0;
    const SE3 T2 = RandomPose(&rng, 0.2, 0.1) * T1;
    Vector6d sq;
    sq << 1, 2, 3, 4, 5, 6;
    const double dt_a = 0.01, dt_b = 0.013;
    ConstantVelocityPriorCost cost(*param, dt_a, dt_b, sq);
    auto* f = new ceres::DynamicAutoDiffCostFunction<CvTwin, 7>(new CvTwin{GetParam(), dt_a, dt_b, sq});
    for (int i = 0; i < 3; ++i) f->AddParameterBlock(param->ambient_size());
    f->SetNumResiduals(6);
    std::unique_ptr<ceres::CostFunction> twin(f);
    CompareJacobians(cost, *twin, *param, {Ambient(*param, T0), Ambient(*param, T1), Ambient(*param, T2)},
                     1e-9, 1e-5);
  }
}

TEST_P(PoseFactors, PosePriorJacobians) {
  const auto param = CreatePoseParameterization(GetParam());
  std::mt19937 rng(6);
  for (int trial = 0; trial < 5; ++trial) {
    const SE3 T_prior = RandomPose(&rng, 1.0, 2.0);
    const SE3 T = RandomPose(&rng, 0.3, 0.2) * T_prior;
    Vector6d sq;
    sq << 10, 20, 30, 1, 2, 3;
    PosePriorCost cost(*param, T_prior, sq);
    auto* f =
        new ceres::DynamicAutoDiffCostFunction<PosePriorTwin, 7>(new PosePriorTwin{GetParam(), T_prior, sq});
    f->AddParameterBlock(param->ambient_size());
    f->SetNumResiduals(6);
    std::unique_ptr<ceres::CostFunction> twin(f);
    CompareJacobians(cost, *twin, *param, {Ambient(*param, T)}, 1e-9, 1e-5);
  }
}

TEST_P(PoseFactors, MarginalPriorJacobians) {
  const auto param = CreatePoseParameterization(GetParam());
  std::mt19937 rng(8);
  LinearPrior prior;
  std::vector<SE3> T;
  for (int i = 0; i < 2; ++i) {
    PriorBlock b;
    b.param = param.get();
    b.T_bar = RandomPose(&rng, 1.0, 2.0);
    prior.blocks.push_back(b);
    T.push_back(RandomPose(&rng, 0.3, 0.2) * b.T_bar);
  }
  std::normal_distribution<double> g;
  prior.R = Eigen::MatrixXd(9, 12);
  for (int i = 0; i < prior.R.size(); ++i) prior.R.data()[i] = g(rng);
  prior.e0 = Eigen::VectorXd(9);
  for (int i = 0; i < 9; ++i) prior.e0[i] = g(rng);
  MarginalPriorCost cost(prior);
  auto* f = new ceres::DynamicAutoDiffCostFunction<MarginalTwin, 7>(new MarginalTwin{GetParam(), prior});
  for (int i = 0; i < 2; ++i) f->AddParameterBlock(param->ambient_size());
  f->SetNumResiduals(9);
  std::unique_ptr<ceres::CostFunction> twin(f);
  CompareJacobians(cost, *twin, *param, {Ambient(*param, T[0]), Ambient(*param, T[1])}, 1e-9, 1e-5);
  // At the linearisation points the residual is e0 and the canonical Jacobian is R.
  std::vector<double> x0 = Ambient(*param, prior.blocks[0].T_bar),
                      x1 = Ambient(*param, prior.blocks[1].T_bar);
  const double* xs[] = {x0.data(), x1.data()};
  Eigen::VectorXd r(9);
  ASSERT_TRUE(cost.Evaluate(xs, r.data(), nullptr));
  EXPECT_LT((r - prior.e0).norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(AllParameterizations, PoseFactors,
                         ::testing::Values("se3", "so3xr3", "euler", "cayley"));

TEST(PoseFactors, ConstantVelocityIsZeroOnAConstantTwist) {
  // T_anchor_cam(t) = T0 Exp(t nu): T_cam_anchor(t) = Exp(-t nu) T0^-1.
  Vector6d nu;
  nu << 0.3, -0.1, 0.2, 0.5, -0.4, 0.1;
  const SE3 T0(ExpSO3(Eigen::Vector3d(0.2, 0.1, -0.3)), Eigen::Vector3d(1, 2, 3));
  auto at = [&](double t) { return (T0 * SE3::Exp(t * nu)).inverse(); };
  const auto param = CreatePoseParameterization("cayley");
  ConstantVelocityPriorCost cost(*param, 0.01, 0.02, Vector6d::Ones());
  Vector6d r;
  cost.Compute(at(0.0), at(0.01), at(0.03), &r, nullptr, nullptr, nullptr);
  EXPECT_LT(r.norm(), 1e-12);
  // A velocity change of 0.1 m/s along x between the intervals.
  Vector6d nu2 = nu;
  nu2[0] += 0.1;
  const SE3 T2 = (at(0.01).inverse() * SE3::Exp(0.02 * nu2)).inverse();
  cost.Compute(at(0.0), at(0.01), T2, &r, nullptr, nullptr, nullptr);
  EXPECT_NEAR(r[0], 0.1, 1e-12);
  EXPECT_LT(r.tail<5>().norm(), 1e-12);
}

TEST(PoseFactors, WhiteNoiseAccelerationInformation) {
  // Var of the mean-twist difference over adjacent intervals = q (dt_a + dt_b) / 3.
  WhiteNoiseAcceleration w;
  w.sigma_acc_trans = 2.0;
  w.sigma_acc_rot = 0.5;
  const Vector6d s = w.SqrtInformation(0.01, 0.02);
  EXPECT_NEAR(s[0], std::sqrt(3.0 / (4.0 * 0.03)), 1e-12);
  EXPECT_NEAR(s[5], std::sqrt(3.0 / (0.25 * 0.03)), 1e-12);
  // And against a simulation of the Wiener process (seeded): the sample
  // variance of the difference of mean velocities.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  const double dt = 1e-4, q = 4.0;
  const int na = 100, nb = 200;  // 0.01 s and 0.02 s
  double sum2 = 0.0;
  const int trials = 4000;
  for (int k = 0; k < trials; ++k) {
    double v = 0.0, sa = 0.0, sb = 0.0;
    for (int i = 0; i < na; ++i) {
      v += std::sqrt(q * dt) * g(rng);
      sa += v * dt;
    }
    const double v_mid = v;
    sa -= v_mid * na * dt;  // relative to the velocity at the joint
    for (int i = 0; i < nb; ++i) {
      v += std::sqrt(q * dt) * g(rng);
      sb += (v - v_mid) * dt;
    }
    const double diff = sb / (nb * dt) - sa / (na * dt);
    sum2 += diff * diff;
  }
  const double var = sum2 / trials;
  EXPECT_NEAR(var, 1.0 / (s[0] * s[0]), 0.1 / (s[0] * s[0]));  // 10 %: 4000 samples
}

}  // namespace
}  // namespace evtrack
