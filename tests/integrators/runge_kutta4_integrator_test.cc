#include "lookahead/integrators/runge_kutta4_integrator.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/discrete_lti_flow.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

TEST(RungeKutta4IntegratorTest, OneStepIsTheDegreeFourTaylorPolynomial) {
  // On x' = lambda x one step multiplies by R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, z = h lambda.
  const double lambda = -3.0;
  const double h = 0.2;
  const double z = h * lambda;
  const test::ScalarLinearSystem system(lambda);
  RungeKutta4Integrator rk4(FixedStepSettings{std::nullopt, 1});
  Vector x = Vector::Ones(1);
  Matrix dx_dx0(1, 1), dx_du(1, 1);
  rk4.AdvanceWithSensitivities(system, 0.0, h, Vector::Zero(1), x, dx_dx0, dx_du);
  const double R = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
  EXPECT_NEAR(x[0], R, 4 * kEps);
  EXPECT_NEAR(dx_dx0(0, 0), R, 4 * kEps);
  // dx/du after one step: h (1 + z/2 + z^2/6 + z^3/24).
  EXPECT_NEAR(dx_du(0, 0), h * (1 + z / 2 + z * z / 6 + z * z * z / 24), 4 * kEps);
  EXPECT_EQ(rk4.statistics().rhs_evaluations, 4);
}

TEST(RungeKutta4IntegratorTest, IntegratesCubicsInTimeExactly) {
  // Order 4: exact on x' = t^p for p <= 3, not for p = 4.
  RungeKutta4Integrator rk4(FixedStepSettings{std::nullopt, 3});
  for (int p = 0; p <= 4; ++p) {
    const test::PolynomialInTime system(p);
    Vector x = Vector::Zero(1);
    rk4.Advance(system, 0.5, 2.0, Vector(0), x);
    const double exact = (std::pow(2.0, p + 1) - std::pow(0.5, p + 1)) / (p + 1);
    if (p <= 3) {
      EXPECT_NEAR(x[0], exact, 16 * kEps * std::abs(exact)) << "p = " << p;
    } else {
      EXPECT_GT(std::abs(x[0] - exact), 1e-6) << "p = 4 must show the truncation error";
    }
  }
}

TEST(RungeKutta4IntegratorTest, MatchesTheExactDiscreteMapOnLtiPlants) {
  for (const LtiPlant& plant : {MakePositionWithDrag(-1.0, 2.0), MakePositionWithDrag(0.5, 2.0),
                                MakeRandomStableLti(4, 2, 11u)}) {
    const Eigen::Index n = plant.state_dimension();
    const Eigen::Index k = plant.input_dimension();
    const int steps = 40;
    const double T = 1.3;
    Vector x0 = Vector::LinSpaced(n, -0.5, 0.8);
    Vector u = Vector::LinSpaced(k, 0.5, -1.5);
    RungeKutta4Integrator rk4(FixedStepSettings{std::nullopt, steps});
    Vector x = x0;
    Matrix dx_dx0(n, n), dx_du(n, k);
    rk4.AdvanceWithSensitivities(plant, 0.0, T, u, x, dx_dx0, dx_du);
    const Matrix P = test::DiscreteLtiPropagator(plant, T, steps, 4);
    Vector w(n + k + 1);
    w << x0, u, 1.0;
    const double tolerance = 1e3 * kEps;  // N = 40 steps, 4 stages, a few roundings each
    EXPECT_LT(test::RelativeError(x, (P * w).head(n)), tolerance) << plant.name();
    EXPECT_LT(test::RelativeError(dx_dx0, P.topLeftCorner(n, n)), tolerance);
    EXPECT_LT(test::RelativeError(dx_du, P.block(0, n, n, k)), tolerance);
  }
}

TEST(RungeKutta4IntegratorTest, SensitivitiesAreTheDerivativeOfTheDiscreteMap) {
  const InvertedPendulumPlant pendulum;
  RungeKutta4Integrator rk4(FixedStepSettings{std::nullopt, 7});
  Vector x0(2);
  x0 << 1.1, 0.6;
  const Vector u = Vector::Constant(1, -0.4);
  Vector x = x0;
  Matrix dx_dx0(2, 2), dx_du(2, 1);
  rk4.AdvanceWithSensitivities(pendulum, 0.0, 2.0, u, x, dx_dx0, dx_du);
  const double h = 1e-5;
  auto flow = [&](Vector start, Vector input) {
    rk4.Advance(pendulum, 0.0, 2.0, input, start);
    return start;
  };
  // Central differences of the 7-step map: error ~ h^2 * third derivative + eps / h ~ 1e-10.
  for (int j = 0; j < 2; ++j) {
    Vector plus = x0, minus = x0;
    plus[j] += h;
    minus[j] -= h;
    EXPECT_LT(test::RelativeError(dx_dx0.col(j), (flow(plus, u) - flow(minus, u)) / (2 * h)),
              1e-8);
  }
  const Vector du = (flow(x0, u.array() + h) - flow(x0, u.array() - h)) / (2 * h);
  EXPECT_LT(test::RelativeError(dx_du, du), 1e-8);
}

}  // namespace
}  // namespace lookahead
