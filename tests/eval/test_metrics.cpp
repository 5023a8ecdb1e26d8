// NRMSE after the affine fit, and correlation, on numbers worked by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "eval/metrics.hpp"

namespace shadescan::eval {
namespace {

TEST(Agreement, AnAffineImageOfTheTruthIsExact) {
  const std::vector<double> truth{0, 1, 4, 9, 16};
  std::vector<double> model;
  for (double t : truth) model.push_back(-3 * t + 7);  // scale and sign are free
  const Agreement a = agreement(model, truth);
  EXPECT_NEAR(a.nrmse, 0.0, 1e-12);
  EXPECT_NEAR(a.correlation, -1.0, 1e-12);
  EXPECT_EQ(a.points, 5u);
}

TEST(Agreement, MatchesAHandComputedFit) {
  // truth 0, 0, 1, 1 against model 0, 1, 0, 1: the fit is the constant 0.5 (a = 0), every
  // residual 0.5, RMSE 0.5 over a range of 1.
  const Agreement a = agreement({0, 1, 0, 1}, {0, 0, 1, 1});
  EXPECT_NEAR(a.nrmse, 0.5, 1e-12);
  EXPECT_NEAR(a.correlation, 0.0, 1e-12);
  // truth 0, 1, 2 against model 0, 0, 1: a = 1.5, b = 0.5, fitted 0.5, 0.5, 2, residuals
  // 0.5, -0.5, 0 -> RMSE sqrt(0.5 / 3) over a range of 2; r = 1 / sqrt(2/3 * 2).
  const Agreement b = agreement({0, 0, 1}, {0, 1, 2});
  EXPECT_NEAR(b.nrmse, std::sqrt(0.5 / 3) / 2, 1e-12);
  EXPECT_NEAR(b.correlation, std::sqrt(0.75), 1e-12);
}

TEST(Agreement, AConstantModelScoresTheTruthsSpread) {
  const Agreement a = agreement({5, 5, 5, 5}, {0, 2, 4, 6});
  // RMSE of the truth about its mean 3: sqrt((9 + 1 + 1 + 9) / 4) = sqrt(5), range 6.
  EXPECT_NEAR(a.nrmse, std::sqrt(5.0) / 6, 1e-12);
  EXPECT_TRUE(std::isnan(a.correlation));
}

TEST(Agreement, AFlatTruthHasNoNrmse) {
  EXPECT_TRUE(std::isnan(agreement({1, 2, 3}, {4, 4, 4}).nrmse));
}

TEST(Agreement, RefusesMismatchedOrTooFewPoints) {
  EXPECT_THROW(agreement({1, 2, 3}, {1, 2}), Error);
  EXPECT_THROW(agreement({1, 2}, {1, 2}), Error);
}

}  // namespace
}  // namespace shadescan::eval
