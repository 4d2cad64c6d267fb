#include "lookahead/integrators/euler_integrator.h"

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

TEST(EulerIntegratorTest, ThreeStepsComputedByHand) {
  // x' = -2 x + u, x0 = 1, u = 1, h = 0.1: x = 0.9, 0.82, 0.756;
  // dx/dx0 = (1 - 0.2)^3 = 0.512; dx/du = h (1 + 0.8 + 0.64) = 0.244.
  const test::ScalarLinearSystem system(-2.0);
  EulerIntegrator euler(FixedStepSettings{0.1, std::nullopt});
  Vector x = Vector::Ones(1);
  Matrix dx_dx0(1, 1), dx_du(1, 1);
  euler.AdvanceWithSensitivities(system, 0.0, 0.3, Vector::Ones(1), x, dx_dx0, dx_du);
  EXPECT_NEAR(x[0], 0.756, 8 * kEps);  // a few roundings per step
  EXPECT_NEAR(dx_dx0(0, 0), 0.512, 8 * kEps);
  EXPECT_NEAR(dx_du(0, 0), 0.244, 8 * kEps);
  EXPECT_EQ(euler.statistics().steps, 3);
  EXPECT_EQ(euler.statistics().rhs_evaluations, 3);
  EXPECT_EQ(euler.statistics().jacobian_evaluations, 3);
}

TEST(EulerIntegratorTest, MatchesTheExactDiscreteMapOnLtiPlants) {
  // N Euler steps on an LTI plant are (I + hM)^N exactly; the map, dx/dx0 and dx/du must agree
  // to rounding: about N * n operations of relative size eps each.
  for (const LtiPlant& plant : {MakePositionWithDrag(-1.0, 2.0), MakePositionWithDrag(0.5, 2.0),
                                MakeRandomStableLti(4, 2, 7u)}) {
    const Eigen::Index n = plant.state_dimension();
    const Eigen::Index k = plant.input_dimension();
    const int steps = 100;
    const double T = 0.7;
    Vector x0 = Vector::LinSpaced(n, 0.3, -0.4);
    Vector u = Vector::LinSpaced(k, 1.0, 2.0);
    EulerIntegrator euler(FixedStepSettings{std::nullopt, steps});
    Vector x = x0;
    Matrix dx_dx0(n, n), dx_du(n, k);
    euler.AdvanceWithSensitivities(plant, 0.0, T, u, x, dx_dx0, dx_du);
    const Matrix P = test::DiscreteLtiPropagator(plant, T, steps, 1);
    Vector w(n + k + 1);
    w << x0, u, 1.0;
    const double tolerance = 1e3 * kEps;  // N = 100 steps times a few roundings, with margin
    EXPECT_LT(test::RelativeError(x, (P * w).head(n)), tolerance) << plant.name();
    EXPECT_LT(test::RelativeError(dx_dx0, P.topLeftCorner(n, n)), tolerance);
    EXPECT_LT(test::RelativeError(dx_du, P.block(0, n, n, k)), tolerance);
  }
}

TEST(EulerIntegratorTest, SensitivitiesAreTheDerivativeOfTheDiscreteMap) {
  // On the nonlinear pendulum: central differences of the Euler map itself (not of the exact
  // flow) agree with the returned sensitivities to the differencing error, ~ eps^(2/3).
  const InvertedPendulumPlant pendulum;
  EulerIntegrator euler(FixedStepSettings{std::nullopt, 50});
  Vector x0(2);
  x0 << 0.4, -0.3;
  const Vector u = Vector::Constant(1, 0.2);
  Vector x = x0;
  Matrix dx_dx0(2, 2), dx_du(2, 1);
  euler.AdvanceWithSensitivities(pendulum, 0.0, 1.5, u, x, dx_dx0, dx_du);
  const double h = 1e-5;
  auto flow = [&](Vector start, Vector input) {
    euler.Advance(pendulum, 0.0, 1.5, input, start);
    return start;
  };
  for (int j = 0; j < 2; ++j) {
    Vector plus = x0, minus = x0;
    plus[j] += h;
    minus[j] -= h;
    const Vector column = (flow(plus, u) - flow(minus, u)) / (2 * h);
    EXPECT_LT(test::RelativeError(dx_dx0.col(j), column), 1e-8);
  }
  const Vector du = (flow(x0, u.array() + h) - flow(x0, u.array() - h)) / (2 * h);
  EXPECT_LT(test::RelativeError(dx_du, du), 1e-8);
}

/// Records the last time at which the right-hand side was evaluated.
class TimeRecorder : public OdeSystem {
 public:
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 0; }
  void Dynamics(double t, const VectorConstRef&, const VectorConstRef&,
                VectorRef xdot) const override {
    last_time_ = t;
    xdot[0] = 0.0;
  }
  double last_time() const { return last_time_; }

 private:
  mutable double last_time_ = std::nan("");
};

TEST(EulerIntegratorTest, AMillionStepsKeepExactTime) {
  // The last Euler step starts at t0 + (N - 1) h to the last bit: times are t0 + i h, never
  // accumulated (accumulation would drift by ~ N eps t = 1e6 * 2e-16 * 1e3 ~ 1e-7).
  const TimeRecorder recorder;
  const double t0 = 0.1;
  const double h = 1e-3;
  const std::int64_t steps = 1000000;
  EulerIntegrator euler(FixedStepSettings{h, std::nullopt});
  Vector x = Vector::Zero(1);
  euler.Advance(recorder, t0, t0 + static_cast<double>(steps) * h, Vector(0), x);
  EXPECT_EQ(euler.statistics().steps, steps);
  EXPECT_EQ(recorder.last_time(), t0 + static_cast<double>(steps - 1) * h);
}

}  // namespace
}  // namespace lookahead
