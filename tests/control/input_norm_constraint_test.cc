// InputNormConstraint: value, gradients and description against hand-worked numbers, and bad
// arguments refused.

#include "lookahead/control/input_norm_constraint.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace lookahead {
namespace {

TEST(InputNormConstraintTest, ValueGradientsAndBadArguments) {
  const InputNormConstraint constraint({1, 2}, 2.0);
  const Vector x = Vector::Zero(1);
  const Vector u = (Vector(3) << 5.0, 1.0, -1.0).finished();
  EXPECT_EQ(constraint.Value(x, u), 2.0);  // 4 - 1 - 1
  Vector dc_dx(1), dc_du(3);
  constraint.Gradients(x, u, dc_dx, dc_du);
  EXPECT_EQ(dc_dx(0), 0.0);
  EXPECT_EQ(dc_du, (Vector(3) << 0.0, -2.0, 2.0).finished());
  EXPECT_EQ(constraint.Describe(), "norm(u[1], u[2]) <= 2");
  EXPECT_THROW(InputNormConstraint({}, 1.0), std::invalid_argument);
  EXPECT_THROW(InputNormConstraint({0, 0}, 1.0), std::invalid_argument);
  EXPECT_THROW(InputNormConstraint({-1}, 1.0), std::invalid_argument);
  EXPECT_THROW(InputNormConstraint({0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
