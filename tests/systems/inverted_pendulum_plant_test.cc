#include "lookahead/systems/inverted_pendulum_plant.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/systems/finite_difference_jacobian.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;
using test::kPi;

Vector PendulumDynamics(const InvertedPendulumPlant& plant, const Vector& x, double u) {
  Vector xdot(2);
  plant.Dynamics(0.0, x, Vector{{u}}, xdot);
  return xdot;
}

TEST(InvertedPendulumPlantTest, DefaultsAreThePapersParameters) {
  const InvertedPendulumPlant plant;
  EXPECT_EQ(plant.a(), 1.0);
  EXPECT_EQ(plant.b(), 0.2);
  EXPECT_EQ(plant.name(), "inverted-pendulum");
  EXPECT_EQ(plant.state_dimension(), 2);
  EXPECT_EQ(plant.input_dimension(), 1);
  EXPECT_EQ(plant.output_dimension(), 1);
  EXPECT_TRUE(plant.has_analytic_jacobians());
  EXPECT_TRUE(plant.has_analytic_output_jacobian());
}

TEST(InvertedPendulumPlantTest, DynamicsMatchPaperEquation32AtKnownStates) {
  // x1' = x2, x2' = a sin(x1) - b x2 + u with a = 1, b = 0.2. Each expected value is worked
  // out by hand from exact sines (sin(pi/6) = 1/2, sin(pi/2) = 1); the tolerance covers
  // the rounding of pi and of a few O(1) sums: 8 eps.
  const InvertedPendulumPlant plant;
  const double tolerance = 8 * kEps;

  // The upper equilibrium with no torque stays put.
  Vector xdot = PendulumDynamics(plant, Vector{{0.0, 0.0}}, 0.0);
  EXPECT_EQ(xdot[0], 0.0);
  EXPECT_EQ(xdot[1], 0.0);

  // Horizontal at rest: gravity pulls with a = 1.
  xdot = PendulumDynamics(plant, Vector{{kPi / 2, 0.0}}, 0.0);
  EXPECT_NEAR(xdot[0], 0.0, tolerance);
  EXPECT_NEAR(xdot[1], 1.0, tolerance);

  // pi/6 moving at 0.3 with u = 0.2: 0.5 - 0.06 + 0.2 = 0.64.
  xdot = PendulumDynamics(plant, Vector{{kPi / 6, 0.3}}, 0.2);
  EXPECT_NEAR(xdot[0], 0.3, tolerance);
  EXPECT_NEAR(xdot[1], 0.64, tolerance);

  // Hanging down (sin(pi) = 0) and spinning at -2 with u = -1: 0 + 0.4 - 1 = -0.6.
  xdot = PendulumDynamics(plant, Vector{{kPi, -2.0}}, -1.0);
  EXPECT_NEAR(xdot[0], -2.0, tolerance);
  EXPECT_NEAR(xdot[1], -0.6, tolerance);
}

TEST(InvertedPendulumPlantTest, DynamicsUseTheGivenParameters) {
  // a = 3, b = 0.5 at x = (-pi/2, 1), u = 0.25: -3 - 0.5 + 0.25 = -3.25.
  const InvertedPendulumPlant plant(3.0, 0.5);
  const Vector xdot = PendulumDynamics(plant, Vector{{-kPi / 2, 1.0}}, 0.25);
  EXPECT_NEAR(xdot[0], 1.0, 8 * kEps);
  EXPECT_NEAR(xdot[1], -3.25, 8 * 4 * kEps);  // terms of size 3: 8 eps of 4
}

TEST(InvertedPendulumPlantTest, AnalyticJacobiansAgreeWithFiniteDifferences) {
  const InvertedPendulumPlant plant(1.5, 0.3);
  for (const Vector& x : {Vector{{0.0, 0.0}}, Vector{{0.4, -1.0}}, Vector{{2.5, 3.0}},
                          Vector{{-7.0, 0.5}}}) {
    for (const double u_value : {-1.0, 0.0, 2.0}) {
      const Vector u{{u_value}};
      Matrix dfdx(2, 2);
      Matrix dfdu(2, 1);
      plant.DynamicsJacobians(0.0, x, u, dfdx, dfdu);

      Matrix fd_dfdx(2, 2);
      CentralDifferenceJacobian(
          [&](const VectorConstRef& xp, VectorRef out) { plant.Dynamics(0.0, xp, u, out); }, x, 2,
          fd_dfdx);
      Matrix fd_dfdu(2, 1);
      CentralDifferenceJacobian(
          [&](const VectorConstRef& up, VectorRef out) { plant.Dynamics(0.0, x, up, out); }, u, 2,
          fd_dfdu);
      // Central differences: truncation h^2 a / 6 <= 5e-10 (h = cbrt(eps) max(1, |z|) <= 4.3e-5)
      // plus rounding eps |f| / h <= 2e-10 (|f| <= 5); 1e-8 leaves more than 10x margin.
      const double tolerance = 1e-8;
      EXPECT_LT((dfdx - fd_dfdx).cwiseAbs().maxCoeff(), tolerance) << "x = " << x.transpose();
      EXPECT_LT((dfdu - fd_dfdu).cwiseAbs().maxCoeff(), tolerance) << "x = " << x.transpose();
      // And the analytic form itself: [[0, 1], [a cos x1, -b]], [0; 1].
      EXPECT_EQ(dfdx(0, 0), 0.0);
      EXPECT_EQ(dfdx(0, 1), 1.0);
      EXPECT_NEAR(dfdx(1, 0), 1.5 * std::cos(x[0]), 2 * kEps);
      EXPECT_EQ(dfdx(1, 1), -0.3);
      EXPECT_EQ(dfdu(0, 0), 0.0);
      EXPECT_EQ(dfdu(1, 0), 1.0);
    }
  }
}

TEST(InvertedPendulumPlantTest, OutputIsTheAngle) {
  const InvertedPendulumPlant plant;
  const Vector x{{0.7, -2.0}};
  Vector y(1);
  plant.Output(x, y);
  EXPECT_EQ(y[0], 0.7);
  Matrix dhdx(1, 2);
  plant.OutputJacobian(x, dhdx);
  EXPECT_EQ(dhdx, (Matrix{{1.0, 0.0}}));
}

TEST(InvertedPendulumPlantTest, RejectsNonFiniteParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double infinity = std::numeric_limits<double>::infinity();
  try {
    InvertedPendulumPlant(nan, 0.2);
    ADD_FAILURE() << "expected std::invalid_argument for a = nan";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("a = nan"), std::string::npos) << error.what();
  }
  try {
    InvertedPendulumPlant(1.0, infinity);
    ADD_FAILURE() << "expected std::invalid_argument for b = inf";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("b = inf"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace lookahead
