// Marginalisation (costs/marginal_prior.h): on a linear-Gaussian problem the
// prior equals the closed-form marginal (information and mean, 1e-9); on a
// nonlinear SE(3) problem, marginalising at the joint optimum keeps it, and
// a prior re-expressed after the estimate moved stays consistent.
#include "costs/marginal_prior.h"

#include <ceres/problem.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>
#include <random>
#include <vector>

#include "costs/pose_factors.h"

namespace evtrack {
namespace {

using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// r = sum_i A_i x_i - c over Euclidean blocks of 2 doubles.
class LinearFactor final : public ceres::CostFunction {
 public:
  LinearFactor(std::vector<Eigen::MatrixXd> A, Eigen::VectorXd c) : A_(std::move(A)), c_(std::move(c)) {
    set_num_residuals(static_cast<int>(c_.size()));
    for (const auto& a : A_) mutable_parameter_block_sizes()->push_back(static_cast<int>(a.cols()));
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    Eigen::Map<Eigen::VectorXd> res(r, c_.size());
    res = -c_;
    for (size_t i = 0; i < A_.size(); ++i) {
      res += A_[i] * Eigen::Map<const Eigen::VectorXd>(x[i], A_[i].cols());
      if (J && J[i]) Eigen::Map<RowMatX>(J[i], A_[i].rows(), A_[i].cols()) = A_[i];
    }
    return true;
  }

 private:
  std::vector<Eigen::MatrixXd> A_;
  Eigen::VectorXd c_;
};

Eigen::MatrixXd Random(int r, int c, std::mt19937* rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = g(*rng);
  return m;
}

struct LinearChain {
  // Blocks x0..x3 (2 doubles); factors: prior on x0, x0-x1, x1-x2, x0-x2, x2-x3.
  std::vector<std::vector<int>> touches = {{0}, {0, 1}, {1, 2}, {0, 2}, {2, 3}};
  std::vector<std::vector<Eigen::MatrixXd>> A;
  std::vector<Eigen::VectorXd> c;
  explicit LinearChain(std::mt19937* rng) {
    for (const auto& t : touches) {
      std::vector<Eigen::MatrixXd> a;
      for (size_t k = 0; k < t.size(); ++k) a.push_back(Random(3, 2, rng));
      A.push_back(a);
      c.push_back(Random(3, 1, rng));
    }
  }
  // Dense J (rows x 8) and c of the factors with index in `which`.
  void Dense(const std::vector<int>& which, Eigen::MatrixXd* J, Eigen::VectorXd* cc) const {
    *J = Eigen::MatrixXd::Zero(3 * which.size(), 8);
    *cc = Eigen::VectorXd(3 * which.size());
    for (size_t f = 0; f < which.size(); ++f) {
      const int i = which[f];
      for (size_t k = 0; k < touches[i].size(); ++k) J->block(3 * f, 2 * touches[i][k], 3, 2) = A[i][k];
      cc->segment(3 * f, 3) = c[i];
    }
  }
};

TEST(MarginalPrior, LinearGaussianMatchesTheClosedFormMarginal) {
  std::mt19937 rng(21);
  const LinearChain chain(&rng);
  // Current values (the linearisation point): arbitrary, not the optimum.
  std::vector<Eigen::VectorXd> x(4);
  for (auto& v : x) v = Random(2, 1, &rng);
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> ids;
  std::vector<double*> ptrs;
  for (auto& v : x) ptrs.push_back(v.data());
  // The factors touching x0 (0, 1, 3), marginalised onto x1, x2.
  for (int i : {0, 1, 3}) {
    std::vector<double*> blocks;
    for (int b : chain.touches[i]) blocks.push_back(ptrs[b]);
    ids.push_back(problem.AddResidualBlock(new LinearFactor(chain.A[i], chain.c[i]), nullptr, blocks));
  }
  std::vector<PriorBlock> blocks(3);
  for (auto& b : blocks) b.size = 2;
  const LinearPrior prior = MarginalizeBlocks(&problem, ids, {ptrs[0], ptrs[1], ptrs[2]}, blocks, 1);
  ASSERT_EQ(prior.blocks.size(), 2u);
  EXPECT_LT((prior.blocks[0].x_bar - x[1]).norm(), 1e-15);

  // Closed form: the Gaussian exp(-0.5 |J y - c|^2) over y = (x0, x1, x2);
  // marginal over (x1, x2): information = inverse of the covariance block,
  // mean = the joint mean's block.
  Eigen::MatrixXd J;
  Eigen::VectorXd c;
  chain.Dense({0, 1, 3}, &J, &c);
  const Eigen::MatrixXd J3 = J.leftCols(6);
  const Eigen::MatrixXd H = J3.transpose() * J3;
  const Eigen::VectorXd mean = H.ldlt().solve(J3.transpose() * c);
  const Eigen::MatrixXd cov = H.inverse();
  const Eigen::MatrixXd info_marg = cov.bottomRightCorner(4, 4).inverse();
  const Eigen::MatrixXd info_prior = prior.R.transpose() * prior.R;
  EXPECT_LT((info_prior - info_marg).norm(), 1e-9 * info_marg.norm()) << info_prior << "\n\n" << info_marg;
  // The prior's mean: argmin |R (y - x_bar) + e0|.
  Eigen::VectorXd x_bar(4);
  x_bar << x[1], x[2];
  const Eigen::VectorXd mean_prior = x_bar - info_prior.ldlt().solve(prior.R.transpose() * prior.e0);
  EXPECT_LT((mean_prior - mean.tail(4)).norm(), 1e-9 * (1 + mean.norm()));

  // The prior plus the factors not marginalised (x1-x2, x2-x3) solve to the
  // joint least-squares solution of all five factors (linear: exact).
  ceres::Problem rest;
  std::vector<Eigen::VectorXd> y = {x[1], x[2], x[3]};
  rest.AddResidualBlock(new MarginalPriorCost(prior), nullptr, {y[0].data(), y[1].data()});
  rest.AddResidualBlock(new LinearFactor(chain.A[2], chain.c[2]), nullptr, {y[0].data(), y[1].data()});
  rest.AddResidualBlock(new LinearFactor(chain.A[4], chain.c[4]), nullptr, {y[1].data(), y[2].data()});
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = so.gradient_tolerance = so.parameter_tolerance = 1e-16;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &rest, &sum);
  Eigen::MatrixXd Jall;
  Eigen::VectorXd call;
  chain.Dense({0, 1, 2, 3, 4}, &Jall, &call);
  const Eigen::VectorXd full = Jall.colPivHouseholderQr().solve(call);
  for (int k = 0; k < 3; ++k)
    EXPECT_LT((y[k] - full.segment(2 * (k + 1), 2)).norm(), 1e-9 * (1 + full.norm())) << k;
}

TEST(MarginalPrior, SchurAndSquareRootAlgebra) {
  std::mt19937 rng(4);
  const Eigen::MatrixXd A = Random(10, 6, &rng);
  const Eigen::MatrixXd H = A.transpose() * A;
  const Eigen::VectorXd b = Random(6, 1, &rng);
  Eigen::MatrixXd Hk;
  Eigen::VectorXd bk;
  SchurComplement(H, b, 2, &Hk, &bk);
  const Eigen::MatrixXd Hrm = H.bottomLeftCorner(4, 2);
  const Eigen::MatrixXd Hmm = H.topLeftCorner(2, 2);
  EXPECT_LT((Hk - (H.bottomRightCorner(4, 4) - Hrm * Hmm.inverse() * Hrm.transpose())).norm(), 1e-10);
  EXPECT_LT((bk - (b.tail(4) - Hrm * Hmm.inverse() * b.head(2))).norm(), 1e-10);
  Eigen::MatrixXd R;
  Eigen::VectorXd e0;
  SqrtFromInformation(Hk, bk, &R, &e0);
  EXPECT_LT((R.transpose() * R - Hk).norm(), 1e-10 * Hk.norm());
  EXPECT_LT((R.transpose() * e0 - bk).norm(), 1e-10);
  // Everything eliminated: an empty prior.
  SchurComplement(H, b, 6, &Hk, &bk);
  EXPECT_EQ(Hk.rows(), 0);
  SqrtFromInformation(Hk, bk, &R, &e0);
  EXPECT_EQ(R.rows(), 0);
  EXPECT_EQ(e0.size(), 0);
  // Rank deficient: one direction without information is dropped.
  Eigen::MatrixXd H2 = Eigen::MatrixXd::Zero(3, 3);
  H2(0, 0) = 4;
  H2(1, 1) = 9;
  SqrtFromInformation(H2, Eigen::Vector3d(2, 3, 0), &R, &e0);
  EXPECT_EQ(R.rows(), 2);
  EXPECT_LT((R.transpose() * R - H2).norm(), 1e-12);
}

// Nonlinear: poses T0..T4 (cayley blocks) with noisy pose measurements and a
// constant-velocity prior. Marginalising T0 at the joint optimum and solving
// the rest with the prior returns the same optimum.
TEST(MarginalPrior, NonlinearMarginalisationAtTheOptimumKeepsIt) {
  const auto param = CreatePoseParameterization("cayley");
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  Vector6d nu;
  nu << 0.4, -0.2, 0.1, 0.6, 0.3, -0.5;
  const double dt = 0.01;
  std::vector<SE3> meas;
  for (int k = 0; k < 5; ++k) {
    Vector6d n;
    for (int i = 0; i < 6; ++i) n[i] = 0.002 * g(rng);
    meas.push_back(SE3::Exp(n) * (SE3::Exp(k * dt * nu)).inverse());
  }
  const Vector6d sq_meas = Vector6d::Constant(100.0);
  WhiteNoiseAcceleration w;
  const Vector6d sq_cv = w.SqrtInformation(dt, dt);
  auto add_all = [&](ceres::Problem* p, std::vector<std::vector<double>>* x, int first,
                     std::vector<ceres::ResidualBlockId>* touching0) {
    for (int k = first; k < 5; ++k) {
      p->AddParameterBlock((*x)[k].data(), 6, param->manifold());
      auto id = p->AddResidualBlock(new PosePriorCost(*param, meas[k], sq_meas), nullptr, (*x)[k].data());
      if (k == 0 && touching0) touching0->push_back(id);
    }
    for (int k = first + 1; k + 1 < 5; ++k) {
      auto id = p->AddResidualBlock(new ConstantVelocityPriorCost(*param, dt, dt, sq_cv), nullptr,
                                    (*x)[k - 1].data(), (*x)[k].data(), (*x)[k + 1].data());
      if (k - 1 == 0 && touching0) touching0->push_back(id);
    }
  };
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.max_num_iterations = 100;
  ceres::Solver::Summary sum;
  std::vector<std::vector<double>> x(5, std::vector<double>(6));
  for (int k = 0; k < 5; ++k) param->FromPose(meas[k], x[k].data());
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem batch(po);
  std::vector<ceres::ResidualBlockId> touching0;
  add_all(&batch, &x, 0, &touching0);
  ceres::Solve(so, &batch, &sum);
  ASSERT_EQ(touching0.size(), 2u);  // its measurement and CV(0, 1, 2)
  std::vector<PriorBlock> blocks(3);
  for (auto& b : blocks) b.param = param.get();
  const LinearPrior prior =
      MarginalizeBlocks(&batch, touching0, {x[0].data(), x[1].data(), x[2].data()}, blocks, 1);
  EXPECT_EQ(prior.rows(), 6);  // 12 residual rows, 6 dimensions eliminated

  std::vector<std::vector<double>> y = x;
  for (int k = 1; k < 5; ++k) {  // start the reduced problem away from the optimum
    Vector6d d;
    for (int i = 0; i < 6; ++i) d[i] = 0.003 * g(rng);
    param->FromPose(SE3::Exp(d) * param->ToPose(x[k].data()), y[k].data());
  }
  ceres::Problem reduced(po);
  add_all(&reduced, &y, 1, nullptr);
  // CV(0,1,2) went into the prior; add_all(first = 1) starts at CV(1,2,3).
  reduced.AddResidualBlock(new MarginalPriorCost(prior), nullptr, {y[1].data(), y[2].data()});
  ceres::Solve(so, &reduced, &sum);
  for (int k = 1; k < 5; ++k) {
    const Vector6d e = (param->ToPose(y[k].data()) * param->ToPose(x[k].data()).inverse()).Log();
    EXPECT_LT(e.norm(), 1e-8) << k;
  }
}

}  // namespace
}  // namespace evtrack
