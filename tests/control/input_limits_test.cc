// InputLimits: validation by name, the description, and the violation measure.

#include "lookahead/control/input_limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "lookahead/control/input_norm_constraint.h"

namespace lookahead {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(InputLimitsTest, BadLimitsAreRefusedByName) {
  InputLimits limits = SymmetricBox(Vector::Constant(2, 1.0));
  EXPECT_NO_THROW(ValidateInputLimits(limits, 2));
  EXPECT_THROW(ValidateInputLimits(limits, 3), std::invalid_argument);  // size != k
  limits.lower(1) = 1.0;                                               // lower == upper
  EXPECT_THROW(ValidateInputLimits(limits, 2), std::invalid_argument);
  limits.lower(1) = std::nan("");
  EXPECT_THROW(ValidateInputLimits(limits, 2), std::invalid_argument);
  limits.lower(1) = -kInf;  // one-sided: allowed
  EXPECT_NO_THROW(ValidateInputLimits(limits, 2));
  limits.gamma = 0.0;
  try {
    ValidateInputLimits(limits, 2);
    FAIL() << "gamma 0 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("gamma"), std::string::npos);
  }
  InputLimits null_constraint;
  null_constraint.constraints.push_back(nullptr);
  EXPECT_THROW(ValidateInputLimits(null_constraint, 2), std::invalid_argument);
  EXPECT_NO_THROW(ValidateInputLimits(InputLimits{}, 2));  // none
}

TEST(InputLimitsTest, DescribeNamesBoxConstraintsAndGamma) {
  InputLimits limits = SymmetricBox(Vector::Constant(1, 2.0), 5.0);
  limits.constraints = {std::make_shared<const InputNormConstraint>(std::vector<int>{0}, 1.5)};
  EXPECT_EQ(DescribeInputLimits(limits), "box [-2, 2], norm(u[0]) <= 1.5, gamma = 5");
  EXPECT_EQ(DescribeInputLimits(InputLimits{}), "none");
}

TEST(InputLimitsTest, ViolationIsTheLargestExcessOverBoxAndConstraints) {
  InputLimits limits = SymmetricBox(Vector::Constant(2, 1.0));
  Matrix states = Matrix::Zero(3, 1), inputs(3, 2);
  inputs << 0.5, -0.2, 1.25, 0.0, 0.0, -1.5;
  EXPECT_DOUBLE_EQ(MaxLimitViolation(limits, states, inputs), 0.5);
  limits.constraints = {std::make_shared<const InputNormConstraint>(std::vector<int>{0, 1}, 0.5)};
  // Row 3: 0.25 - 2.25 = -2 below zero.
  EXPECT_DOUBLE_EQ(MaxLimitViolation(limits, states, inputs), 2.0);
  EXPECT_EQ(MaxLimitViolation(InputLimits{}, states, inputs), 0.0);
}

}  // namespace
}  // namespace lookahead
