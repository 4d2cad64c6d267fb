#include "lookahead/analysis/line_fit.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

TEST(FitLine, RecoversAnExactLine) {
  const std::vector<double> x{-1.0, 0.5, 2.0, 3.0};
  std::vector<double> y;
  for (double xi : x) y.push_back(1.5 - 2.25 * xi);
  const auto fit = FitLine(x, y);
  ASSERT_TRUE(fit.has_value());
  // Exact data: only rounding in the centred sums, a few eps of the values' size.
  EXPECT_NEAR(fit->slope, -2.25, 16 * kEps * 8);
  EXPECT_NEAR(fit->intercept, 1.5, 16 * kEps * 8);
  EXPECT_EQ(fit->points, 4);
}

TEST(FitLine, MatchesTheNormalEquationsOnNoisyData) {
  // Closed form for x = 0, 1, 2 and y = 0, 2, 1: slope 1/2, intercept 1/2.
  const auto fit = FitLine({0.0, 1.0, 2.0}, {0.0, 2.0, 1.0});
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->slope, 0.5, 8 * kEps);
  EXPECT_NEAR(fit->intercept, 0.5, 8 * kEps);
}

TEST(FitLine, IsEmptyWithoutTwoDistinctAbscissae) {
  EXPECT_FALSE(FitLine({1.0}, {2.0}).has_value());
  EXPECT_FALSE(FitLine({1.0, 1.0, 1.0}, {0.0, 1.0, 2.0}).has_value());
  EXPECT_THROW(FitLine({1.0, 2.0}, {1.0}), std::invalid_argument);
}

TEST(FitLogLogLine, RecoversAPowerLawAndSkipsPointsAtOrBelowTheFloor) {
  // |y| = 3 h^4 with one point under the floor (a round-off plateau) and one non-finite.
  std::vector<double> h{0.1, 0.05, 0.025, 0.0125, 1e-4, 0.2};
  std::vector<double> y;
  for (double hi : h) y.push_back(-3.0 * std::pow(hi, 4));
  y[4] = 1e-20;
  y[5] = std::numeric_limits<double>::quiet_NaN();
  const auto fit = FitLogLogLine(h, y, 1e-15);
  ASSERT_TRUE(fit.has_value());
  EXPECT_EQ(fit->points, 4);
  EXPECT_NEAR(fit->slope, 4.0, 1e-12);
  EXPECT_NEAR(std::exp(fit->intercept), 3.0, 1e-11);
}

}  // namespace
}  // namespace lookahead
