// The banded solve of the lean window solver (solvers/window/lean_window.h).
// The solver against the Ceres window: tests/solvers/window_test.cc
// (LeanWindowSolverTakesTheCeresWindowsSteps).
#include "solvers/window/lean_window.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

namespace evtrack {
namespace {

Eigen::MatrixXd RandomBandedSpd(int n, int bw, std::mt19937* rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);  // lower band of a factor
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - bw); j <= i; ++j) B(i, j) = g(*rng) + (i == j ? 3.0 : 0.0);
  return B * B.transpose();  // band bw, positive definite
}

TEST(LeanWindow, BandedCholeskyEqualsDenseCholesky) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int bw : {0, 5, 11, 17, 29}) {
    const int n = 30;
    const Eigen::MatrixXd A = RandomBandedSpd(n, std::min(bw, n - 1) / 2, &rng);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) b[i] = g(rng);
    Eigen::VectorXd z;
    ASSERT_TRUE(SolveBandedSpd(A, bw, b, &z));
    const Eigen::VectorXd ref = A.llt().solve(b);
    EXPECT_LT((z - ref).norm(), 1e-10 * ref.norm()) << bw;
  }
}

TEST(LeanWindow, BandedCholeskyRefusesIndefiniteMatrices) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(12, 12);
  A(7, 7) = -1.0;
  Eigen::VectorXd z;
  EXPECT_FALSE(SolveBandedSpd(A, 6, Eigen::VectorXd::Ones(12), &z));
}

}  // namespace
}  // namespace evtrack
