#include "costs/robust_loss.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/status.h"

namespace evtrack {
namespace {

double Rho(const ceres::LossFunction* loss, double s) {
  if (loss == nullptr) return s;
  double rho[3];
  loss->Evaluate(s, rho);
  return rho[0];
}

TEST(RobustLoss, NamesAndErrors) {
  EXPECT_THAT(LossNames(),
              ::testing::UnorderedElementsAre("none", "huber", "cauchy", "tukey", "softl1", "arctan"));
  EXPECT_EQ(CreateLoss("none", 1.0), nullptr);
  for (const auto& n : LossNames())
    if (n != "none") {
      EXPECT_NE(CreateLoss(n, 50.0), nullptr) << n;
    }
  try {
    CreateLoss("hubber", 50.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("hubber"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("huber"));
  }
  EXPECT_THROW(CreateLoss("huber", 0.0), Error);
  EXPECT_THROW(CreateLoss("huber", -1.0), Error);
  EXPECT_THROW(CreateLoss("cauchy", std::nan("")), Error);
  std::string why;
  EXPECT_FALSE(CheckLoss("tukey", 0.0, &why));
  EXPECT_THAT(why, ::testing::HasSubstr("scale"));
  EXPECT_TRUE(CheckLoss("tukey", 3.0, &why));
}

// Closed forms at the documented scale (residual units), a = 50.
TEST(RobustLoss, ClosedFormsInResidualUnits) {
  const double a = 50.0, a2 = a * a;
  for (double r : {0.0, 10.0, 49.0, 51.0, 120.0, 255.0}) {
    const double s = r * r;
    EXPECT_NEAR(Rho(CreateLoss("huber", a).get(), s), r <= a ? s : 2 * a * r - a2, 1e-9 * (1 + s)) << r;
    EXPECT_NEAR(Rho(CreateLoss("cauchy", a).get(), s), a2 * std::log1p(s / a2), 1e-9 * (1 + s)) << r;
    EXPECT_NEAR(Rho(CreateLoss("tukey", a).get(), s),
                r <= a ? a2 / 3 * (1 - std::pow(1 - s / a2, 3)) : a2 / 3, 1e-9 * (1 + s))
        << r;
    EXPECT_NEAR(Rho(CreateLoss("softl1", a).get(), s), 2 * a2 * (std::sqrt(1 + s / a2) - 1), 1e-9 * (1 + s))
        << r;
    EXPECT_NEAR(Rho(CreateLoss("arctan", a).get(), s), a2 * std::atan(s / a2), 1e-9 * (1 + s)) << r;
  }
  // All behave like s for residuals much smaller than the scale.
  for (const auto& n : LossNames()) EXPECT_NEAR(Rho(CreateLoss(n, a).get(), 1.0), 1.0, 1e-3) << n;
}

}  // namespace
}  // namespace evtrack
