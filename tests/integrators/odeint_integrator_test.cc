// Tests of the Boost.Odeint integrators odeint-rk4, odeint-dopri5, odeint-rk78 and
// odeint-bulirsch-stoer against closed forms:
// accuracy of state and sensitivities, observed order, landing on t1, the position example
// (paper Eqs. 28-29), failures, statistics, Clone and resizing between systems.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "lookahead/core/errors.h"
#include "lookahead/integrators/odeint_bulirsch_stoer_integrator.h"
#include "lookahead/integrators/odeint_dopri5_integrator.h"
#include "lookahead/integrators/odeint_fehlberg78_integrator.h"
#include "lookahead/integrators/odeint_runge_kutta4_integrator.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::HarmonicOscillator;
using test::kEps;
using test::PolynomialInTime;
using test::RelativeError;
using test::ScalarLinearSystem;

// x' = 1 before t = 0.5 and NaN after: the state turns non-finite mid-interval.
class NanAfterHalfSystem : public OdeSystem {
 public:
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 0; }
  void Dynamics(double t, const VectorConstRef& /*x*/, const VectorConstRef& /*u*/,
                VectorRef xdot) const override {
    xdot[0] = t < 0.5 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double /*t*/, const VectorConstRef& /*x*/, const VectorConstRef& /*u*/,
                         MatrixRef dfdx, MatrixRef /*dfdu*/) const override {
    dfdx(0, 0) = 0.0;
  }
};

// x' = x^2, x(0) = 1: x = 1 / (1 - t) blows up at t = 1.
class BlowUpSystem : public OdeSystem {
 public:
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 0; }
  void Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& /*u*/,
                VectorRef xdot) const override {
    xdot[0] = x[0] * x[0];
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double /*t*/, const VectorConstRef& x, const VectorConstRef& /*u*/,
                         MatrixRef dfdx, MatrixRef /*dfdu*/) const override {
    dfdx(0, 0) = 2.0 * x[0];
  }
};

// Forced Van der Pol oscillator, x1' = x2, x2' = mu (1 - x1^2) x2 - x1 + u1 + x1 u2: nonlinear in
// x and in (x, u), for the discrete-exactness check of the RK4 sensitivities.
class ForcedVanDerPol : public OdeSystem {
 public:
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 2; }
  void Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot[0] = x[1];
    xdot[1] = kMu * (1.0 - x[0] * x[0]) * x[1] - x[0] + u[0] + x[0] * u[1];
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override {
    dfdx(0, 0) = 0.0;
    dfdx(0, 1) = 1.0;
    dfdx(1, 0) = -2.0 * kMu * x[0] * x[1] - 1.0 + u[1];
    dfdx(1, 1) = kMu * (1.0 - x[0] * x[0]);
    dfdu(0, 0) = 0.0;
    dfdu(0, 1) = 0.0;
    dfdu(1, 0) = 1.0;
    dfdu(1, 1) = x[0];
  }

 private:
  static constexpr double kMu = 0.8;
};

Vector Vec1(double value) { return Vector::Constant(1, value); }
Vector Vec2(double a, double b) {
  Vector v(2);
  v << a, b;
  return v;
}

struct FlowWithSensitivities {
  Vector x;
  Matrix dx_dx0;
  Matrix dx_du;
};

FlowWithSensitivities AdvanceAll(Integrator& integrator, const OdeSystem& system, double t0,
                                 double t1, const Vector& x0, const Vector& u) {
  FlowWithSensitivities result{x0, Matrix(x0.size(), x0.size()), Matrix(x0.size(), u.size())};
  integrator.AdvanceWithSensitivities(system, t0, t1, u, result.x, result.dx_dx0, result.dx_du);
  return result;
}

// The oscillator is affine in (x0, u), so its exact sensitivities are differences of the exact
// flow (exact up to rounding).
FlowWithSensitivities OscillatorExact(const HarmonicOscillator& oscillator, double duration,
                                      const Vector& x0, double u) {
  const Vector base = oscillator.Flow(duration, Vector::Zero(2), 0.0);
  FlowWithSensitivities exact{oscillator.Flow(duration, x0, u), Matrix(2, 2), Matrix(2, 1)};
  exact.dx_dx0.col(0) = oscillator.Flow(duration, Vec2(1.0, 0.0), 0.0) - base;
  exact.dx_dx0.col(1) = oscillator.Flow(duration, Vec2(0.0, 1.0), 0.0) - base;
  exact.dx_du.col(0) = oscillator.Flow(duration, Vector::Zero(2), 1.0) - base;
  return exact;
}

FixedStepSettings Steps(int count) { return FixedStepSettings{std::nullopt, count}; }

// --- odeint-rk4 -------------------------------------------------------------------------------

constexpr double kLambda = -1.3;
constexpr double kScalarX0 = 0.7;
constexpr double kScalarU = 0.4;

TEST(OdeintRungeKutta4Test, ScalarLinearMatchesTheDiscreteRk4MapToRounding) {
  // For x' = lambda x + u, one RK4 step is x -> R(z) x + (R(z) - 1) u / lambda with
  // R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, z = lambda h. So N steps give exactly
  // x_N = R^N x0 + (R^N - 1) u / lambda, dx_N/dx0 = R^N, dx_N/du = (R^N - 1) / lambda.
  const ScalarLinearSystem system(kLambda);
  constexpr int kSteps = 20;
  constexpr double kDuration = 1.0;
  OdeintRungeKutta4Integrator integrator(Steps(kSteps));
  const auto result =
      AdvanceAll(integrator, system, 0.0, kDuration, Vec1(kScalarX0), Vec1(kScalarU));
  const double z = kLambda * kDuration / kSteps;
  const double amplification = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
  const double power = std::pow(amplification, kSteps);
  // Rounding only: a few eps per step over 20 steps.
  const double tolerance = 64.0 * kSteps * kEps;
  EXPECT_NEAR(result.x[0], power * kScalarX0 + (power - 1.0) * kScalarU / kLambda, tolerance);
  EXPECT_NEAR(result.dx_dx0(0, 0), power, tolerance);
  EXPECT_NEAR(result.dx_du(0, 0), (power - 1.0) / kLambda, tolerance);
}

TEST(OdeintRungeKutta4Test, ScalarLinearAgreesWithTheFlowToTheRk4Error) {
  const ScalarLinearSystem system(kLambda);
  constexpr int kSteps = 20;
  constexpr double kDuration = 1.0;
  OdeintRungeKutta4Integrator integrator(Steps(kSteps));
  const auto result =
      AdvanceAll(integrator, system, 0.0, kDuration, Vec1(kScalarX0), Vec1(kScalarU));
  // Leading RK4 global error: R(z)^N - e^{N z} ~ -N z^5 / 120 e^{lambda T}, which multiplies
  // (x0 + u / lambda) in x, 1 in dx/dx0 and 1 / lambda in dx/du. Allow twice the leading term.
  const double h = kDuration / kSteps;
  const double growth_error = kDuration * std::pow(std::abs(kLambda), 5) * std::pow(h, 4) / 120.0 *
                              std::exp(kLambda * kDuration);
  EXPECT_NEAR(result.x[0], system.Flow(kDuration, kScalarX0, kScalarU),
              2.0 * growth_error * std::abs(kScalarX0 + kScalarU / kLambda));
  EXPECT_NEAR(result.dx_dx0(0, 0), system.FlowDx0(kDuration), 2.0 * growth_error);
  EXPECT_NEAR(result.dx_du(0, 0), system.FlowDu(kDuration), 2.0 * growth_error / std::abs(kLambda));
  // And the error is really there (RK4 is not exact here): more than half the leading term.
  EXPECT_GT(std::abs(result.dx_dx0(0, 0) - system.FlowDx0(kDuration)), 0.5 * growth_error);
}

TEST(OdeintRungeKutta4Test, HarmonicOscillatorAgreesWithTheFlowToTheRk4Error) {
  constexpr double kOmega = 2.0;
  const HarmonicOscillator oscillator(kOmega);
  constexpr int kSteps = 30;
  constexpr double kDuration = 1.5;
  const Vector x0 = Vec2(1.0, -0.5);
  constexpr double kU = 0.3;
  OdeintRungeKutta4Integrator integrator(Steps(kSteps));
  const auto result = AdvanceAll(integrator, oscillator, 0.0, kDuration, x0, Vec1(kU));
  const auto exact = OscillatorExact(oscillator, kDuration, x0, kU);
  // Per step |R(i omega h) - e^{i omega h}| ~ (omega h)^5 / 120 of the rotating amplitude; over
  // N steps N (omega h)^5 / 120, and x2 carries a factor omega. Twice the leading term, relative
  // to max(1, |exact|) as RelativeError measures.
  const double h = kDuration / kSteps;
  const double per_unit = kSteps * std::pow(kOmega * h, 5) / 120.0 * std::max(1.0, kOmega);
  EXPECT_LT(RelativeError(result.x, exact.x), 2.0 * per_unit * 1.5);
  EXPECT_LT(RelativeError(result.dx_dx0, exact.dx_dx0), 2.0 * per_unit);
  EXPECT_LT(RelativeError(result.dx_du, exact.dx_du), 2.0 * per_unit);
}

// log2 of the error ratio between consecutive step halvings.
template <class ErrorFunction>
void ExpectOrderFour(ErrorFunction error_of_steps, const std::string& what) {
  // N = 10 ... 80 over T = 1: |z| = |lambda| h <= 0.2 is in the asymptotic regime (the next
  // error term is O(z) relative, shifting the observed order by < 0.1) and the smallest error
  // is ~1e-9, far above rounding (~1e-14).
  double previous = error_of_steps(10);
  for (int steps = 20; steps <= 80; steps *= 2) {
    const double current = error_of_steps(steps);
    const double order = std::log2(previous / current);
    EXPECT_NEAR(order, 4.0, 0.1) << what << " from " << steps / 2 << " to " << steps << " steps";
    previous = current;
  }
}

TEST(OdeintRungeKutta4Test, ObservedOrderIsFourForStateAndInputSensitivity) {
  const ScalarLinearSystem scalar(kLambda);
  constexpr double kOmega = 2.0;
  const HarmonicOscillator oscillator(kOmega);
  const Vector x0 = Vec2(1.0, -0.5);
  constexpr double kU = 0.3;
  const auto exact = OscillatorExact(oscillator, 1.0, x0, kU);
  auto scalar_run = [&](int steps) {
    OdeintRungeKutta4Integrator integrator(Steps(steps));
    return AdvanceAll(integrator, scalar, 0.0, 1.0, Vec1(kScalarX0), Vec1(kScalarU));
  };
  auto oscillator_run = [&](int steps) {
    OdeintRungeKutta4Integrator integrator(Steps(steps));
    return AdvanceAll(integrator, oscillator, 0.0, 1.0, x0, Vec1(kU));
  };
  ExpectOrderFour(
      [&](int steps) {
        return std::abs(scalar_run(steps).x[0] - scalar.Flow(1.0, kScalarX0, kScalarU));
      },
      "scalar x");
  ExpectOrderFour(
      [&](int steps) { return std::abs(scalar_run(steps).dx_du(0, 0) - scalar.FlowDu(1.0)); },
      "scalar dx/du");
  ExpectOrderFour([&](int steps) { return (oscillator_run(steps).x - exact.x).norm(); },
                  "oscillator x");
  ExpectOrderFour([&](int steps) { return (oscillator_run(steps).dx_du - exact.dx_du).norm(); },
                  "oscillator dx/du");
}

TEST(OdeintRungeKutta4Test, SensitivitiesAreTheDerivativeOfTheDiscreteMap) {
  // Nonlinear system: the augmented RK4 result must equal the derivative of the RK4 map itself,
  // checked by central differences of Advance.
  const ForcedVanDerPol system;
  const Vector x0 = Vec2(0.9, -0.4);
  const Vector u = Vec2(0.3, -0.2);
  constexpr double kT0 = 0.2;
  constexpr double kT1 = 1.7;
  OdeintRungeKutta4Integrator integrator(Steps(15));
  const auto result = AdvanceAll(integrator, system, kT0, kT1, x0, u);
  // Central differences with delta = 1e-5: truncation ~ delta^2 |x'''| ~ 1e-10, rounding
  // ~ eps / delta ~ 2e-11; 1e-8 leaves a margin of 100 and is far below the RK4 error of a
  // wrong (continuous) derivative at 15 steps.
  constexpr double kDelta = 1e-5;
  constexpr double kTolerance = 1e-8;
  auto advance = [&](const Vector& x_start, const Vector& input) {
    Vector x = x_start;
    integrator.Advance(system, kT0, kT1, input, x);
    return x;
  };
  Matrix fd_dx0(2, 2);
  Matrix fd_du(2, 2);
  for (int j = 0; j < 2; ++j) {
    const Vector e = Vector::Unit(2, j) * kDelta;
    fd_dx0.col(j) = (advance(x0 + e, u) - advance(x0 - e, u)) / (2.0 * kDelta);
    fd_du.col(j) = (advance(x0, u + e) - advance(x0, u - e)) / (2.0 * kDelta);
  }
  EXPECT_LT(RelativeError(result.dx_dx0, fd_dx0), kTolerance);
  EXPECT_LT(RelativeError(result.dx_du, fd_du), kTolerance);
  // The state of the augmented run is the plain run's state (same arithmetic on x; a few eps).
  EXPECT_LT(RelativeError(result.x, advance(x0, u)), 16.0 * kEps);
}

TEST(OdeintRungeKutta4Test, StepSizeGridLandsOnT1AndCountsSteps) {
  // h = 0.3 over [0.1, 1.0]: steps at 0.1 + i 0.3 end at 1.0 exactly (3 steps). A degree-3
  // polynomial in time is integrated exactly by RK4 (Simpson's rule per step) only when the last
  // step ends on t1.
  const PolynomialInTime cubic(3);
  OdeintRungeKutta4Integrator integrator(FixedStepSettings{0.3, std::nullopt});
  Vector x = Vec1(2.0);
  integrator.Advance(cubic, 0.1, 1.0, Vector(0), x);
  const double exact = 2.0 + (std::pow(1.0, 4) - std::pow(0.1, 4)) / 4.0;
  EXPECT_NEAR(x[0], exact, 16.0 * kEps);  // rounding of 3 steps
  EXPECT_EQ(integrator.statistics().steps, 3);
  // h = 0.4 over [0, 1]: 0, 0.4, 0.8, then a shortened step to 1.
  integrator.ResetStatistics();
  OdeintRungeKutta4Integrator shortened(FixedStepSettings{0.4, std::nullopt});
  x = Vec1(0.0);
  shortened.Advance(cubic, 0.0, 1.0, Vector(0), x);
  EXPECT_NEAR(x[0], 0.25, 16.0 * kEps);
  EXPECT_EQ(shortened.statistics().steps, 3);
}

TEST(OdeintRungeKutta4Test, StatisticsCountFourEvaluationsPerStepAndAccumulate) {
  const ScalarLinearSystem system(kLambda);
  OdeintRungeKutta4Integrator integrator(Steps(7));
  Vector x = Vec1(1.0);
  integrator.Advance(system, 0.0, 1.0, Vec1(0.0), x);
  EXPECT_EQ(integrator.statistics().calls, 1);
  EXPECT_EQ(integrator.statistics().steps, 7);
  EXPECT_EQ(integrator.statistics().rhs_evaluations, 28);
  EXPECT_EQ(integrator.statistics().jacobian_evaluations, 0);
  AdvanceAll(integrator, system, 1.0, 2.0, x, Vec1(0.0));
  EXPECT_EQ(integrator.statistics().calls, 2);
  EXPECT_EQ(integrator.statistics().steps, 14);
  EXPECT_EQ(integrator.statistics().rhs_evaluations, 56);
  EXPECT_EQ(integrator.statistics().sensitivity_rhs_evaluations, 28);
  EXPECT_EQ(integrator.statistics().jacobian_evaluations, 28);
  EXPECT_EQ(integrator.statistics().rejected_steps, 0);
  integrator.ResetStatistics();
  EXPECT_EQ(integrator.statistics().rhs_evaluations, 0);
}

TEST(OdeintRungeKutta4Test, RejectsBadSettings) {
  EXPECT_THROW(OdeintRungeKutta4Integrator(FixedStepSettings{-0.1, std::nullopt}),
               std::invalid_argument);
  EXPECT_THROW(OdeintRungeKutta4Integrator(FixedStepSettings{std::nullopt, 0}),
               std::invalid_argument);
  try {
    OdeintRungeKutta4Integrator integrator(FixedStepSettings{0.1, 10});
    FAIL() << "both step_size and step_count accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("step_size"), std::string::npos) << error.what();
  }
  try {
    OdeintRungeKutta4Integrator integrator(FixedStepSettings{std::nullopt, -3});
    FAIL() << "step_count = -3 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("step_count"), std::string::npos) << error.what();
  }
}

TEST(OdeintRungeKutta4Test, NonFiniteStateThrowsSolverError) {
  const NanAfterHalfSystem system;
  OdeintRungeKutta4Integrator integrator(Steps(10));
  Vector x = Vec1(0.0);
  try {
    integrator.Advance(system, 0.0, 1.0, Vector(0), x);
    FAIL() << "NaN state accepted";
  } catch (const SolverError& error) {
    EXPECT_EQ(error.scheme(), "odeint-rk4");
    EXPECT_EQ(error.flag_name(), "NON_FINITE_STATE");
    EXPECT_GE(error.time(), 0.5);
  }
}

// --- odeint-dopri5 ----------------------------------------------------------------------------

OdeintDopri5Integrator::Options TightDopri5Options() {
  OdeintDopri5Integrator::Options options;
  options.rtol = 1e-10;
  options.atol = 1e-10;
  return options;
}

// The controller keeps every local error estimate below atol + rtol (|x| + h |x'|), i.e. about
// 1e-10 times O(1) here, and dopri5 propagates the 5th-order solution, whose local error is
// below that 4th-order estimate. The global error is the accumulation of the local errors over
// the 10 to 160 steps these problems take, on flows that do not amplify perturbations by more
// than e^{1.5}; 100 tolerances, relative to max(1, |exact|), bound it and still fail for a
// result only 1e-8 accurate (the default rtol).
constexpr double kDopri5ToleranceMultiple = 100.0;

TEST(OdeintDopri5Test, ScalarLinearMatchesTheFlowWithinTheTolerance) {
  const ScalarLinearSystem system(kLambda);
  OdeintDopri5Integrator integrator(TightDopri5Options());
  const auto result = AdvanceAll(integrator, system, 0.5, 2.5, Vec1(kScalarX0), Vec1(kScalarU));
  const double bound = kDopri5ToleranceMultiple * 1e-10;
  EXPECT_LT(RelativeError(result.x, Vec1(system.Flow(2.0, kScalarX0, kScalarU))), bound);
  EXPECT_LT(RelativeError(result.dx_dx0, Vec1(system.FlowDx0(2.0))), bound);
  EXPECT_LT(RelativeError(result.dx_du, Vec1(system.FlowDu(2.0))), bound);
  EXPECT_GT(integrator.statistics().steps, 1);
}

TEST(OdeintDopri5Test, HarmonicOscillatorMatchesTheFlowWithinTheTolerance) {
  constexpr double kOmega = 2.0;
  const HarmonicOscillator oscillator(kOmega);
  const Vector x0 = Vec2(1.0, -0.5);
  constexpr double kU = 0.3;
  constexpr double kDuration = 3.0;
  OdeintDopri5Integrator integrator(TightDopri5Options());
  const auto result = AdvanceAll(integrator, oscillator, 0.0, kDuration, x0, Vec1(kU));
  const auto exact = OscillatorExact(oscillator, kDuration, x0, kU);
  const double bound = kDopri5ToleranceMultiple * 1e-10;
  EXPECT_LT(RelativeError(result.x, exact.x), bound);
  EXPECT_LT(RelativeError(result.dx_dx0, exact.dx_dx0), bound);
  EXPECT_LT(RelativeError(result.dx_du, exact.dx_du), bound);
  // The plain Advance reaches the same accuracy on x.
  Vector x = x0;
  integrator.Advance(oscillator, 0.0, kDuration, Vec1(kU), x);
  EXPECT_LT(RelativeError(x, exact.x), bound);
}

TEST(OdeintDopri5Test, LooserToleranceGivesLargerErrorAndFewerSteps) {
  // Guards against a tolerance that is ignored (or swapped rtol/atol semantics).
  constexpr double kOmega = 2.0;
  const HarmonicOscillator oscillator(kOmega);
  const Vector x0 = Vec2(1.0, -0.5);
  const auto exact = OscillatorExact(oscillator, 5.0, x0, 0.3);
  OdeintDopri5Integrator tight(TightDopri5Options());
  OdeintDopri5Integrator::Options loose_options;
  loose_options.rtol = 1e-5;
  loose_options.atol = 1e-5;
  OdeintDopri5Integrator loose(loose_options);
  const auto tight_result = AdvanceAll(tight, oscillator, 0.0, 5.0, x0, Vec1(0.3));
  const auto loose_result = AdvanceAll(loose, oscillator, 0.0, 5.0, x0, Vec1(0.3));
  EXPECT_LT(loose.statistics().steps, tight.statistics().steps);
  EXPECT_LT(RelativeError(tight_result.x, exact.x), RelativeError(loose_result.x, exact.x));
  EXPECT_LT(RelativeError(loose_result.x, exact.x), kDopri5ToleranceMultiple * 1e-5);
}

TEST(OdeintDopri5Test, QuarticInTimeIsExactAndChainedCallsLandOnEachT1) {
  // dopri5 is order 5: its quadrature is exact for t^4, so any error comes from rounding or from
  // not ending on t1 (an overshoot by d changes x by ~ t1^4 d).
  const PolynomialInTime quartic(4);
  OdeintDopri5Integrator integrator(TightDopri5Options());
  const double times[] = {0.3, 0.75, 1.2, 1.7};
  Vector x = Vec1(-1.0);
  for (int i = 0; i + 1 < 4; ++i) {
    integrator.Advance(quartic, times[i], times[i + 1], Vector(0), x);
    const double exact = -1.0 + (std::pow(times[i + 1], 5) - std::pow(0.3, 5)) / 5.0;
    // Rounding of a few dozen steps on values of size ~3.
    EXPECT_NEAR(x[0], exact, 256.0 * kEps * std::abs(exact)) << "at t1 = " << times[i + 1];
  }
  EXPECT_EQ(integrator.statistics().calls, 3);
  EXPECT_GE(integrator.statistics().steps, 3);
}

TEST(OdeintDopri5Test, StatisticsCountSixEvaluationsPerAttemptPlusTwoPerCall) {
  // Per call: f(t0) (the FSAL derivative) and one probe for the starting step; per attempted
  // step: 6 new stages (7-stage FSAL scheme, the first stage reused).
  constexpr double kOmega = 2.0;
  const HarmonicOscillator oscillator(kOmega);
  OdeintDopri5Integrator integrator(TightDopri5Options());
  Vector x = Vec2(1.0, 0.0);
  integrator.Advance(oscillator, 0.0, 2.0, Vec1(0.1), x);
  const auto& stats = integrator.statistics();
  EXPECT_GT(stats.steps, 0);
  EXPECT_EQ(stats.rhs_evaluations, 2 + 6 * (stats.steps + stats.rejected_steps));
  EXPECT_EQ(stats.jacobian_evaluations, 0);
  const IntegratorStatistics first = stats;
  AdvanceAll(integrator, oscillator, 2.0, 4.0, x, Vec1(0.1));
  EXPECT_EQ(stats.calls, 2);
  EXPECT_GT(stats.steps, first.steps);
  EXPECT_EQ(stats.rhs_evaluations, 4 + 6 * (stats.steps + stats.rejected_steps));
  EXPECT_EQ(stats.sensitivity_rhs_evaluations, stats.rhs_evaluations - first.rhs_evaluations);
  EXPECT_EQ(stats.jacobian_evaluations, stats.sensitivity_rhs_evaluations);
}

TEST(OdeintDopri5Test, RejectedStepsAreCountedOnAFastOscillation) {
  // A fast oscillation with a long interval: the controller rejects at least once somewhere
  // while adapting (the error estimate exceeds 1 after a growth step).
  const HarmonicOscillator fast(40.0);
  OdeintDopri5Integrator integrator(TightDopri5Options());
  Vector x = Vec2(1.0, 0.0);
  integrator.Advance(fast, 0.0, 5.0, Vec1(0.0), x);
  EXPECT_GT(integrator.statistics().rejected_steps, 0);
}

TEST(OdeintDopri5Test, StateOnlyErrorControlIgnoresTheSensitivitiesInTheNorm) {
  // x0 = u = 0 keeps x identically 0 while dx/dx0 = e^{lambda t} is not trivial. With the
  // sensitivities out of the error norm the controller sees zero error and grows the step;
  // with them in, it must resolve e^{lambda t}.
  const ScalarLinearSystem system(-0.7);
  OdeintDopri5Integrator::Options without_options = TightDopri5Options();
  without_options.sensitivity_error_control = false;
  OdeintDopri5Integrator controlled(TightDopri5Options());
  OdeintDopri5Integrator uncontrolled(without_options);
  const auto a = AdvanceAll(controlled, system, 0.0, 10.0, Vec1(0.0), Vec1(0.0));
  const auto b = AdvanceAll(uncontrolled, system, 0.0, 10.0, Vec1(0.0), Vec1(0.0));
  EXPECT_EQ(a.x[0], 0.0);
  EXPECT_EQ(b.x[0], 0.0);
  EXPECT_LT(uncontrolled.statistics().steps, controlled.statistics().steps);
  EXPECT_LT(RelativeError(a.dx_dx0, Vec1(system.FlowDx0(10.0))), kDopri5ToleranceMultiple * 1e-10);
}

TEST(OdeintDopri5Test, StateOnlyErrorControlTakesTheStepsOfThePlainState) {
  // With only x in the norm, the augmented run sees the same error estimates as Advance on x
  // alone, so it takes the same steps; the sensitivities follow those steps. For x0 = 1, u = 0,
  // dx/dx0 = x = e^{lambda t}, so dx/dx0 is as accurate as x.
  const ScalarLinearSystem system(kLambda);
  OdeintDopri5Integrator::Options options = TightDopri5Options();
  options.sensitivity_error_control = false;
  OdeintDopri5Integrator augmented(options);
  OdeintDopri5Integrator plain(options);
  const auto result = AdvanceAll(augmented, system, 0.0, 4.0, Vec1(1.0), Vec1(0.0));
  Vector x = Vec1(1.0);
  plain.Advance(system, 0.0, 4.0, Vec1(0.0), x);
  EXPECT_EQ(augmented.statistics().steps, plain.statistics().steps);
  EXPECT_EQ(augmented.statistics().rejected_steps, plain.statistics().rejected_steps);
  EXPECT_NEAR(result.x[0], x[0], 4.0 * kEps);  // same arithmetic on x
  const double bound = kDopri5ToleranceMultiple * 1e-10;
  EXPECT_LT(RelativeError(result.x, Vec1(system.FlowDx0(4.0))), bound);
  EXPECT_LT(RelativeError(result.dx_dx0, Vec1(system.FlowDx0(4.0))), bound);
}

TEST(OdeintDopri5Test, MaxStepsExceededThrowsSolverError) {
  OdeintDopri5Integrator::Options options = TightDopri5Options();
  options.max_steps = 1;
  OdeintDopri5Integrator integrator(options);
  const HarmonicOscillator oscillator(2.0);
  Vector x = Vec2(1.0, 0.0);
  try {
    integrator.Advance(oscillator, 0.0, 100.0, Vec1(0.0), x);
    FAIL() << "100 time units in one step";
  } catch (const SolverError& error) {
    EXPECT_EQ(error.scheme(), "odeint-dopri5");
    EXPECT_EQ(error.flag_name(), "MAX_STEPS_EXCEEDED");
    EXPECT_GT(error.time(), 0.0);  // one step was taken
    EXPECT_LT(error.time(), 100.0);
    EXPECT_GT(error.step(), 0.0);
  }
}

TEST(OdeintDopri5Test, FiniteTimeBlowUpThrowsStepSizeUnderflow) {
  // x' = x^2 from x = 1 blows up at t = 1: the steps shrink towards 1 until they fall below
  // 1e-14 * max(1, |t|).
  const BlowUpSystem system;
  OdeintDopri5Integrator::Options options = TightDopri5Options();
  OdeintDopri5Integrator integrator(options);
  Vector x = Vec1(1.0);
  try {
    integrator.Advance(system, 0.0, 2.0, Vector(0), x);
    FAIL() << "integrated through a singularity";
  } catch (const SolverError& error) {
    EXPECT_EQ(error.scheme(), "odeint-dopri5");
    EXPECT_EQ(error.flag_name(), "STEP_SIZE_UNDERFLOW") << error.what();
    EXPECT_NEAR(error.time(), 1.0, 1e-6);  // stuck just before the singularity
  }
}

TEST(OdeintDopri5Test, NonFiniteStateThrowsSolverError) {
  const NanAfterHalfSystem system;
  OdeintDopri5Integrator integrator(TightDopri5Options());
  Vector x = Vec1(0.0);
  try {
    integrator.Advance(system, 0.0, 1.0, Vector(0), x);
    FAIL() << "NaN state accepted";
  } catch (const SolverError& error) {
    EXPECT_EQ(error.scheme(), "odeint-dopri5");
    EXPECT_EQ(error.flag_name(), "NON_FINITE_STATE");
    EXPECT_GT(error.time(), 0.5);
  }
}

TEST(OdeintDopri5Test, RejectsBadOptionsNamingThem) {
  auto expect_named = [](OdeintDopri5Integrator::Options options, const std::string& name) {
    try {
      OdeintDopri5Integrator integrator(options);
      FAIL() << name << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
    }
  };
  OdeintDopri5Integrator::Options options;
  options.rtol = 0.0;
  expect_named(options, "rtol");
  options = {};
  options.rtol = std::numeric_limits<double>::quiet_NaN();
  expect_named(options, "rtol");
  options = {};
  options.atol = -1e-8;
  expect_named(options, "atol");
  options = {};
  options.max_steps = 0;
  expect_named(options, "max_steps");
}

// --- odeint-rk78 and odeint-bulirsch-stoer ---------------------------------------------------

// As for dopri5: every local error below the tolerance, accumulated over the steps of a flow
// that amplifies by at most e^{1.5}: 100 tolerances bound the global error.
TEST(OdeintHighOrderTest, HarmonicOscillatorMatchesTheFlowWithinTheTolerance) {
  const HarmonicOscillator oscillator(2.0);
  const Vector x0 = Vec2(1.0, -0.5);
  const auto exact = OscillatorExact(oscillator, 3.0, x0, 0.3);
  for (const double tolerance : {1e-8, 1e-12}) {
    const OdeintAdaptiveOptions options{tolerance, tolerance, 100000, true};
    OdeintFehlberg78Integrator rk78(options);
    OdeintBulirschStoerIntegrator bulirsch_stoer(options);
    for (Integrator* integrator : {static_cast<Integrator*>(&rk78),
                                   static_cast<Integrator*>(&bulirsch_stoer)}) {
      const auto result = AdvanceAll(*integrator, oscillator, 0.0, 3.0, x0, Vec1(0.3));
      const double bound = 100.0 * tolerance;
      EXPECT_LT(RelativeError(result.x, exact.x), bound) << integrator->name() << tolerance;
      EXPECT_LT(RelativeError(result.dx_dx0, exact.dx_dx0), bound) << integrator->name();
      EXPECT_LT(RelativeError(result.dx_du, exact.dx_du), bound) << integrator->name();
      Vector x = x0;
      integrator->Advance(oscillator, 0.0, 3.0, Vec1(0.3), x);
      EXPECT_LT(RelativeError(x, exact.x), bound) << integrator->name();
    }
  }
}

TEST(OdeintHighOrderTest, HighOrderTakesFewerStepsThanDopri5AtTightTolerance) {
  // Order 8 (and Bulirsch-Stoer's extrapolation) against order 5 at rtol 1e-12: steps scale
  // like tol^(-1/(p+1)), so both need fewer steps than dopri5; guards against a scheme that is
  // silently another one.
  const HarmonicOscillator oscillator(2.0);
  const OdeintAdaptiveOptions options{1e-12, 1e-12, 100000, true};
  OdeintDopri5Integrator dopri5(options);
  OdeintFehlberg78Integrator rk78(options);
  OdeintBulirschStoerIntegrator bulirsch_stoer(options);
  for (Integrator* integrator : {static_cast<Integrator*>(&dopri5), static_cast<Integrator*>(&rk78),
                                 static_cast<Integrator*>(&bulirsch_stoer)}) {
    AdvanceAll(*integrator, oscillator, 0.0, 3.0, Vec2(1.0, -0.5), Vec1(0.3));
  }
  EXPECT_LT(rk78.statistics().steps, dopri5.statistics().steps / 2);
  EXPECT_LT(bulirsch_stoer.statistics().steps, dopri5.statistics().steps / 2);
}

TEST(OdeintHighOrderTest, Rk78StateOnlyErrorControlIgnoresTheSensitivitiesInTheNorm) {
  // As for dopri5: x = 0 throughout, dx/dx0 = e^{lambda t}.
  const ScalarLinearSystem system(-0.7);
  OdeintAdaptiveOptions options{1e-10, 1e-10, 100000, true};
  OdeintFehlberg78Integrator controlled(options);
  options.sensitivity_error_control = false;
  OdeintFehlberg78Integrator uncontrolled(options);
  const auto a = AdvanceAll(controlled, system, 0.0, 10.0, Vec1(0.0), Vec1(0.0));
  AdvanceAll(uncontrolled, system, 0.0, 10.0, Vec1(0.0), Vec1(0.0));
  EXPECT_LT(uncontrolled.statistics().steps, controlled.statistics().steps);
  EXPECT_LT(RelativeError(a.dx_dx0, Vec1(system.FlowDx0(10.0))), 100.0 * 1e-10);
}

TEST(OdeintHighOrderTest, BadOptionsAreRefusedByName) {
  OdeintAdaptiveOptions options;
  options.rtol = 0.0;
  EXPECT_THROW(OdeintFehlberg78Integrator{options}, std::invalid_argument);
  EXPECT_THROW(OdeintBulirschStoerIntegrator{options}, std::invalid_argument);
  options = {};
  options.sensitivity_error_control = false;
  try {
    OdeintBulirschStoerIntegrator integrator(options);
    FAIL() << "odeint-bulirsch-stoer has no state-only error control";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("sensitivity_error_control"), std::string::npos);
  }
  options.max_steps = 1;
  options.sensitivity_error_control = true;
  OdeintBulirschStoerIntegrator limited(options);
  const HarmonicOscillator oscillator(2.0);
  Vector x = Vec2(1.0, -0.5);
  EXPECT_THROW(limited.Advance(oscillator, 0.0, 30.0, Vec1(0.3), x), SolverError);
}

// --- both -------------------------------------------------------------------------------------

TEST(OdeintIntegratorsTest, PositionExampleMatchesPaperEquations28And29) {
  constexpr double kRampSlope = 2.0;
  const Vector x0 = Vec2(0.3, -0.8);
  constexpr double kU = 1.7;
  for (const double a : {-1.0, 0.5}) {
    const LtiPlant plant = MakePositionWithDrag(a, kRampSlope);
    for (const double horizon : {0.5, 1.0, 3.0}) {
      // Eq. 28: g = x1 + (e^{aT} - 1)/a x2 + (e^{aT} - 1)/a^2 u - T u / a - r T.
      const double growth = std::expm1(a * horizon);
      const double g = x0[0] + growth / a * x0[1] + growth / (a * a) * kU - horizon * kU / a -
                       kRampSlope * horizon;
      // Eq. 29: dg/du = (e^{aT} - 1 - a T) / a^2.
      const double dg_du = (growth - a * horizon) / (a * a);

      OdeintRungeKutta4Integrator rk4;  // 100 steps
      OdeintDopri5Integrator dopri5(TightDopri5Options());
      const auto rk4_result = AdvanceAll(rk4, plant, 0.0, horizon, x0, Vec1(kU));
      const auto dopri5_result = AdvanceAll(dopri5, plant, 0.0, horizon, x0, Vec1(kU));
      const double rk4_g = (plant.C() * rk4_result.x)(0);
      const double rk4_dg_du = (plant.C() * rk4_result.dx_du)(0, 0);
      const double dopri5_g = (plant.C() * dopri5_result.x)(0);
      const double dopri5_dg_du = (plant.C() * dopri5_result.dx_du)(0, 0);

      // RK4 is exact on the eigenvalue-0 (polynomial) part; the e^{aT} mode carries
      // R(ah)^N - e^{aT} ~ T a^5 h^4 / 120 e^{aT}, times (x2 + u / a) / a in g and 1 / a^2 in
      // dg/du. Twice that leading term plus rounding of 100 steps.
      const double h = horizon / 100.0;
      const double mode_error =
          horizon * std::pow(std::abs(a), 5) * std::pow(h, 4) / 120.0 * std::exp(a * horizon);
      const double rounding = 256.0 * kEps * std::max(1.0, std::abs(g));
      EXPECT_NEAR(rk4_g, g, 2.0 * mode_error * std::abs((x0[1] + kU / a) / a) + rounding)
          << "a = " << a << ", T = " << horizon;
      EXPECT_NEAR(rk4_dg_du, dg_du, 2.0 * mode_error / (a * a) + rounding)
          << "a = " << a << ", T = " << horizon;
      const double bound = kDopri5ToleranceMultiple * 1e-10;
      EXPECT_NEAR(dopri5_g, g, bound * std::max(1.0, std::abs(g)))
          << "a = " << a << ", T = " << horizon;
      EXPECT_NEAR(dopri5_dg_du, dg_du, bound * std::max(1.0, std::abs(dg_du)))
          << "a = " << a << ", T = " << horizon;
    }
  }
}

TEST(OdeintIntegratorsTest, CloneHasTheSameSettingsAndGivesTheSameResult) {
  const HarmonicOscillator oscillator(2.0);
  const Vector x0 = Vec2(1.0, -0.5);
  OdeintRungeKutta4Integrator rk4(Steps(13));
  OdeintDopri5Integrator::Options options = TightDopri5Options();
  options.max_steps = 500;
  options.sensitivity_error_control = false;
  OdeintDopri5Integrator dopri5(options);
  for (Integrator* original : {static_cast<Integrator*>(&rk4), static_cast<Integrator*>(&dopri5)}) {
    const auto reference = AdvanceAll(*original, oscillator, 0.0, 1.3, x0, Vec1(0.2));
    const std::unique_ptr<Integrator> clone = original->Clone();
    EXPECT_EQ(clone->name(), original->name());
    EXPECT_EQ(clone->is_fixed_step(), original->is_fixed_step());
    EXPECT_EQ(clone->statistics().calls, 0);
    const auto cloned = AdvanceAll(*clone, oscillator, 0.0, 1.3, x0, Vec1(0.2));
    // Same settings, same deterministic arithmetic: identical results.
    EXPECT_EQ(cloned.x, reference.x) << original->name();
    EXPECT_EQ(cloned.dx_dx0, reference.dx_dx0) << original->name();
    EXPECT_EQ(cloned.dx_du, reference.dx_du) << original->name();
    EXPECT_EQ(clone->statistics().steps, original->statistics().steps);
  }
  EXPECT_EQ(rk4.name(), "odeint-rk4");
  EXPECT_EQ(dopri5.name(), "odeint-dopri5");
  EXPECT_TRUE(rk4.is_fixed_step());
  EXPECT_FALSE(dopri5.is_fixed_step());
  const auto rk4_clone = rk4.Clone();
  EXPECT_EQ(dynamic_cast<OdeintRungeKutta4Integrator&>(*rk4_clone).settings().step_count, 13);
  const auto dopri5_clone = dopri5.Clone();
  const auto& cloned_options = dynamic_cast<OdeintDopri5Integrator&>(*dopri5_clone).options();
  EXPECT_EQ(cloned_options.rtol, options.rtol);
  EXPECT_EQ(cloned_options.atol, options.atol);
  EXPECT_EQ(cloned_options.max_steps, 500);
  EXPECT_FALSE(cloned_options.sensitivity_error_control);
}

TEST(OdeintIntegratorsTest, ScratchResizesBetweenSystemsOfDifferentDimension) {
  // odeint's internal buffers must follow the state size (always_resizer on Eigen vectors):
  // one integrator used on n = 1, then n = 2, then n = 1 again matches fresh integrators.
  const ScalarLinearSystem scalar(kLambda);
  const HarmonicOscillator oscillator(2.0);
  const Vector x0 = Vec2(1.0, -0.5);
  std::unique_ptr<Integrator> reused_list[] = {
      std::make_unique<OdeintRungeKutta4Integrator>(Steps(9)),
      std::make_unique<OdeintDopri5Integrator>(TightDopri5Options())};
  for (auto& reused : reused_list) {
    const auto first = AdvanceAll(*reused, scalar, 0.0, 1.0, Vec1(kScalarX0), Vec1(kScalarU));
    Vector plain = x0;
    reused->Advance(oscillator, 0.0, 1.0, Vec1(0.2), plain);
    const auto second = AdvanceAll(*reused, oscillator, 0.0, 1.0, x0, Vec1(0.2));
    const auto third = AdvanceAll(*reused, scalar, 0.0, 1.0, Vec1(kScalarX0), Vec1(kScalarU));

    const auto fresh_scalar = reused->Clone();
    const auto expected_scalar =
        AdvanceAll(*fresh_scalar, scalar, 0.0, 1.0, Vec1(kScalarX0), Vec1(kScalarU));
    const auto fresh_oscillator = reused->Clone();
    const auto expected_oscillator =
        AdvanceAll(*fresh_oscillator, oscillator, 0.0, 1.0, x0, Vec1(0.2));
    Vector expected_plain = x0;
    reused->Clone()->Advance(oscillator, 0.0, 1.0, Vec1(0.2), expected_plain);

    EXPECT_EQ(first.x, expected_scalar.x) << reused->name();
    EXPECT_EQ(third.x, expected_scalar.x) << reused->name();
    EXPECT_EQ(third.dx_du, expected_scalar.dx_du) << reused->name();
    EXPECT_EQ(second.x, expected_oscillator.x) << reused->name();
    EXPECT_EQ(second.dx_dx0, expected_oscillator.dx_dx0) << reused->name();
    EXPECT_EQ(plain, expected_plain) << reused->name();
  }
}

TEST(OdeintIntegratorsTest, ZeroInputDimensionGivesEmptyInputSensitivity) {
  const PolynomialInTime quadratic(2);
  OdeintRungeKutta4Integrator rk4(Steps(4));
  OdeintDopri5Integrator dopri5(TightDopri5Options());
  for (Integrator* integrator :
       {static_cast<Integrator*>(&rk4), static_cast<Integrator*>(&dopri5)}) {
    const auto result = AdvanceAll(*integrator, quadratic, 0.0, 1.5, Vec1(1.0), Vector(0));
    EXPECT_NEAR(result.x[0], 1.0 + std::pow(1.5, 3) / 3.0, 64.0 * kEps) << integrator->name();
    EXPECT_EQ(result.dx_dx0(0, 0), 1.0) << integrator->name();  // x' does not depend on x
    EXPECT_EQ(result.dx_du.cols(), 0);
  }
}

}  // namespace
}  // namespace lookahead
