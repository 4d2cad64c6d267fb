// GainSchedule: constant and ramp values, bad parameters.

#include "lookahead/control/gain_schedule.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace lookahead {
namespace {

TEST(GainScheduleTest, DefaultIsOne) {
  const GainSchedule gain;
  EXPECT_EQ(gain.Value(0.0), 1.0);
  EXPECT_EQ(gain.Value(100.0), 1.0);
  EXPECT_TRUE(gain.is_constant());
}

TEST(GainScheduleTest, ConstantAndRamp) {
  const GainSchedule constant(20.0);
  EXPECT_EQ(constant.Value(-1.0), 20.0);
  EXPECT_EQ(constant.Value(3.0), 20.0);
  const GainSchedule ramp = GainSchedule::Ramp(1.0, 5.0, 2.0);
  EXPECT_FALSE(ramp.is_constant());
  EXPECT_EQ(ramp.Value(-0.5), 1.0);
  EXPECT_EQ(ramp.Value(0.0), 1.0);
  // 1 + 4 * 0.25 and 1 + 4 * 0.75, exact in binary.
  EXPECT_EQ(ramp.Value(0.5), 2.0);
  EXPECT_EQ(ramp.Value(1.5), 4.0);
  EXPECT_EQ(ramp.Value(2.0), 5.0);
  EXPECT_EQ(ramp.Value(9.0), 5.0);
  EXPECT_NE(ramp.Describe().find("ramp"), std::string::npos);
}

TEST(GainScheduleTest, RejectsNonPositive) {
  for (double bad : {0.0, -1.0}) {
    try {
      GainSchedule gain(bad);
      ADD_FAILURE() << "no throw for alpha = " << bad;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("alpha"), std::string::npos) << error.what();
    }
  }
  try {
    GainSchedule::Ramp(0.0, 5.0, 1.0);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("alpha0"), std::string::npos) << error.what();
  }
  EXPECT_THROW(GainSchedule::Ramp(1.0, -5.0, 1.0), std::invalid_argument);
  try {
    GainSchedule::Ramp(1.0, 5.0, 0.0);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("ramp_time"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace lookahead
