// PaddedAxisRange: every point strictly inside the range, by the margin, on linear and log
// axes; one value, non-finite and (log) non-positive values, none at all, a bad margin.
#include "lookahead/io/padded_axis_range.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace lookahead {
namespace {

constexpr double kAxisNan = std::numeric_limits<double>::quiet_NaN();

TEST(PaddedAxisRangeTest, LinearAndLogMargins) {
  const auto linear = PaddedAxisRange({2.0, 12.0, 7.0}, false, 0.1);
  ASSERT_TRUE(linear.has_value());
  // Span 10, one unit each side; 1e-12: a few roundings at scale 10.
  EXPECT_NEAR(linear->min, 1.0, 1e-12);
  EXPECT_NEAR(linear->max, 13.0, 1e-12);
  // Decades 0.01..1000 (span 5 decades), half a decade each side.
  const auto log = PaddedAxisRange({0.01, 1000.0, -3.0, 0.0, kAxisNan, 5.0}, true, 0.1);
  ASSERT_TRUE(log.has_value());
  EXPECT_NEAR(std::log10(log->min), -2.5, 1e-12);
  EXPECT_NEAR(std::log10(log->max), 3.5, 1e-12);
}

TEST(PaddedAxisRangeTest, OneValueInTheMiddle) {
  const auto log = PaddedAxisRange({300.0, 300.0}, true);
  ASSERT_TRUE(log.has_value());
  EXPECT_NEAR(std::log10(log->min), std::log10(300.0) - 0.5, 1e-12);
  EXPECT_NEAR(std::log10(log->max), std::log10(300.0) + 0.5, 1e-12);
  const auto linear = PaddedAxisRange({-4.0}, false);
  ASSERT_TRUE(linear.has_value());
  EXPECT_DOUBLE_EQ(linear->min, -6.0);
  EXPECT_DOUBLE_EQ(linear->max, -2.0);
  const auto zero = PaddedAxisRange({0.0}, false);
  ASSERT_TRUE(zero.has_value());
  EXPECT_DOUBLE_EQ(zero->min, -0.5);
  EXPECT_DOUBLE_EQ(zero->max, 0.5);
}

TEST(PaddedAxisRangeTest, NothingToScaleAndBadMargin) {
  EXPECT_FALSE(PaddedAxisRange({}, false).has_value());
  EXPECT_FALSE(PaddedAxisRange({kAxisNan, -1.0, 0.0}, true).has_value());
  EXPECT_THROW(PaddedAxisRange({1.0, 2.0}, false, -0.1), std::invalid_argument);
  EXPECT_THROW(PaddedAxisRange({1.0, 2.0}, false, kAxisNan), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
