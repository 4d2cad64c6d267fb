#include "lookahead/kernels/fixed_step_grid.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace lookahead {
namespace {

TEST(FixedStepGridTest, StepCountDividesTheInterval) {
  const FixedStepGrid grid(0.0, 0.15, FixedStepSettings{std::nullopt, 100});
  EXPECT_EQ(grid.step_count(), 100);
  EXPECT_DOUBLE_EQ(grid.step_size(), 0.0015);
  EXPECT_EQ(grid.time(0), 0.0);
  EXPECT_EQ(grid.time(100), 0.15);  // exactly t1, not 100 * 0.0015
}

TEST(FixedStepGridTest, DefaultIsTheHundredStepsOfThePaper) {
  const FixedStepGrid grid(1.0, 2.0, FixedStepSettings{});
  EXPECT_EQ(grid.step_count(), 100);
}

TEST(FixedStepGridTest, StepSizeThatDividesUpToRoundingAddsNoSliver) {
  // 35 / 0.01 is 3500.0000000000005 in floating point: it must be 3500 steps.
  const FixedStepGrid grid(0.0, 35.0, FixedStepSettings{0.01, std::nullopt});
  EXPECT_EQ(grid.step_count(), 3500);
  EXPECT_EQ(grid.time(3500), 35.0);
  const FixedStepGrid shifted(0.3, 0.6, FixedStepSettings{0.1, std::nullopt});
  EXPECT_EQ(shifted.step_count(), 3);
}

TEST(FixedStepGridTest, LateIntervalsOfALongRunAddNoSliver) {
  // Regression: at t ~ 255 the interval t1 - t0 is known to ~eps * 256 only, far more than
  // 64 eps relative to the quotient; a sampled loop over [t, t + 1] with h = 0.01 must still
  // take 100 steps.
  for (double t0 : {254.99999999999997, 255.01, 1000.3, 12345.67}) {
    const double t1 = t0 + 1.0;
    const FixedStepGrid grid(t0, t1, FixedStepSettings{0.01, std::nullopt});
    EXPECT_EQ(grid.step_count(), 100) << "t0 = " << t0;
  }
}

TEST(FixedStepGridTest, StepSizeThatDoesNotDivideShortensTheLastStep) {
  const FixedStepGrid grid(0.0, 1.0, FixedStepSettings{0.3, std::nullopt});
  EXPECT_EQ(grid.step_count(), 4);
  EXPECT_DOUBLE_EQ(grid.time(3), 0.9);
  EXPECT_EQ(grid.time(4), 1.0);
}

TEST(FixedStepGridTest, TimesAreComputedNotAccumulated) {
  // t0 + i h exactly as one multiply-add, for every i: no drift from repeated addition.
  const double t0 = 0.1;
  const double h = 1e-3;
  const FixedStepGrid grid(t0, t0 + 1e6 * h, FixedStepSettings{h, std::nullopt});
  for (std::int64_t i : {std::int64_t{1}, std::int64_t{12345}, std::int64_t{999999}}) {
    EXPECT_EQ(grid.time(i), t0 + static_cast<double>(i) * h);
  }
  EXPECT_EQ(grid.time(grid.step_count()), t0 + 1e6 * h);
}

TEST(FixedStepSettingsTest, BadSettingsAreRefusedByName) {
  EXPECT_THROW(ValidateFixedStepSettings({0.0, std::nullopt}), std::invalid_argument);
  EXPECT_THROW(ValidateFixedStepSettings({-0.1, std::nullopt}), std::invalid_argument);
  EXPECT_THROW(ValidateFixedStepSettings({std::nullopt, 0}), std::invalid_argument);
  EXPECT_THROW(ValidateFixedStepSettings({0.1, 10}), std::invalid_argument);
  try {
    ValidateFixedStepSettings({std::nullopt, 0});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("step_count = 0"), std::string::npos);
  }
  EXPECT_NO_THROW(ValidateFixedStepSettings({0.1, std::nullopt}));
  EXPECT_NO_THROW(ValidateFixedStepSettings({std::nullopt, 1}));
}

}  // namespace
}  // namespace lookahead
