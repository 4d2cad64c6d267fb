#include "lookahead/analysis/equilibrium.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "lookahead/core/errors.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

// Newton stops at |[f; h - r]|_inf <= 1e-13; the state then sits within a few times that.
constexpr double kNewtonTolerance = 1e-12;

TEST(EquilibriumTest, PositionExampleInRampCoordinates) {
  // x1' = x2 - r, x2' = a x2 + u, y = x1: at rest x2 = r, u = -a r, x1 = target.
  const double a = -1.0, ramp = 2.0, target = 0.25;
  const LtiPlant plant = MakePositionWithDrag(a, ramp);
  const Equilibrium point = FindEquilibrium(plant, Vector::Constant(1, target));
  EXPECT_NEAR(point.x(0), target, kNewtonTolerance);
  EXPECT_NEAR(point.x(1), ramp, kNewtonTolerance);
  EXPECT_NEAR(point.u(0), -a * ramp, kNewtonTolerance);
}

TEST(EquilibriumTest, PendulumAtConstantTarget) {
  // x* = (r, 0), u* = -a sin r, found by Newton from the far start x = 0, u = 0.
  const InvertedPendulumPlant plant(1.0, 0.2);
  const double r = std::numbers::pi / 6.0;
  const Equilibrium point = FindEquilibrium(plant, Vector::Constant(1, r));
  EXPECT_NEAR(point.x(0), r, kNewtonTolerance);
  EXPECT_NEAR(point.x(1), 0.0, kNewtonTolerance);
  EXPECT_NEAR(point.u(0), -std::sin(r), kNewtonTolerance);
}

TEST(EquilibriumTest, RejectsBadInput) {
  const InvertedPendulumPlant plant;
  EXPECT_THROW(FindEquilibrium(plant, Vector::Zero(2)), std::invalid_argument);
  EXPECT_THROW(FindEquilibrium(plant, Vector::Constant(1, std::nan(""))), std::invalid_argument);
  EquilibriumOptions options;
  options.initial_x = Vector::Zero(3);
  EXPECT_THROW(FindEquilibrium(plant, Vector::Zero(1), options), std::invalid_argument);
  options = {};
  options.tolerance = 0.0;
  EXPECT_THROW(FindEquilibrium(plant, Vector::Zero(1), options), std::invalid_argument);
}

TEST(EquilibriumTest, SingularNewtonMatrixIsASolverError) {
  // y = x2 with x2' = u has no equilibrium with both outputs fixed: [[A, B], [C, 0]] singular
  // for x1' = 0 (x1 unobservable and uncontrollable).
  Matrix A = Matrix::Zero(2, 2), B(2, 1), C(1, 2);
  B << 0, 1;
  C << 0, 1;
  const LtiPlant plant(A, B, C);
  EXPECT_THROW(FindEquilibrium(plant, Vector::Constant(1, 1.0)), SolverError);
}

}  // namespace
}  // namespace lookahead
