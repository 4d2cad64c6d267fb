// Floquet multipliers along a periodic reference (ComputeFloquetMultipliers, FindReferencePeriod):
// the common period of sinusoids and their sums; an LTI loop against exp(P J) (continuous),
// (I + dt J)^N (the Euler loop) and the N-th power of the one-sample map (sampled-data); the
// pendulum sine of paper Fig. 5 at alpha = 1 and 20 with the Lyapunov exponents of the same
// loop; an expression plant the toolkit does not ship; the refusals by name.

#include "lookahead/analysis/floquet_multipliers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

#include "lookahead/analysis/reference_period.h"
#include "lookahead/analysis/tracking_linearization.h"
#include "lookahead/analysis/tracking_lyapunov.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/ramp_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/control/sum_reference.h"
#include "lookahead/expression/expression_plant.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/expect_invalid_argument.h"

namespace lookahead {
namespace {

std::shared_ptr<const Reference> FloquetSine(double omega) {
  return std::make_shared<const SinusoidReference>(Vector::Constant(1, 0.2),
                                                   Vector::Constant(1, 0.5), omega, 0.3);
}

TEST(ReferencePeriod, SinusoidsAndTheirSums) {
  EXPECT_NEAR(*FindReferencePeriod(*FloquetSine(0.9)), 2.0 * M_PI / 0.9, 1e-14);
  const SumReference sum({FloquetSine(1.0), FloquetSine(1.5),
                          std::make_shared<const ConstantReference>(Vector::Constant(1, 2.0))});
  EXPECT_NEAR(*FindReferencePeriod(sum), 4.0 * M_PI, 1e-13);
  const SinusoidReference components(Vector::Zero(2), Vector::Ones(2),
                                     (Vector(2) << 2.0, 3.0).finished(), Vector::Zero(2));
  EXPECT_NEAR(*FindReferencePeriod(components), 2.0 * M_PI, 1e-13);
  // A zero amplitude does not vary: its frequency does not count.
  const SinusoidReference one_varies(Vector::Zero(2), (Vector(2) << 1.0, 0.0).finished(),
                                     (Vector(2) << 2.0, std::sqrt(2.0)).finished(),
                                     Vector::Zero(2));
  EXPECT_NEAR(*FindReferencePeriod(one_varies), M_PI, 1e-14);
  EXPECT_FALSE(FindReferencePeriod(SumReference({FloquetSine(1.0), FloquetSine(std::sqrt(2.0))})));
  EXPECT_FALSE(FindReferencePeriod(ConstantReference(Vector::Constant(1, 1.0))));
  EXPECT_FALSE(FindReferencePeriod(RampReference(Vector::Zero(1), Vector::Ones(1))));
}

// r = 0.2 + 0.5 sin(omega t + 0.3) on the position with drag: an LTI loop.
ClosedLoopCase FloquetLtiCase(double omega) {
  ClosedLoopCase c;
  c.label = "drag sine floquet";
  c.plant = std::make_shared<const LtiPlant>(MakePositionWithDrag(-0.6));
  c.reference = FloquetSine(omega);
  c.predictor.horizon = 0.6;
  c.controller.gain = GainSchedule(1.5);
  c.predictor.lookahead.step_count = 20;
  c.simulation.loop.step_size = 0.02;
  c.simulation.output_step = 0.02;
  c.simulation.t_final = 40.0;
  c.error_window = {0.0, 40.0};
  return c;
}

// DF of the continuous loop, DPhi of one step: constant on an LTI plant (any point gives it).
Matrix FloquetLtiJacobian(const ClosedLoopCase& c, bool step) {
  TrackingLinearization linearization(c);
  const int m = linearization.dimension();
  Vector next(m);
  Matrix jacobian(m, m);
  if (step) {
    linearization.Step(0.0, Vector::Zero(m), next, jacobian);
  } else {
    linearization.Rate(0.0, Vector::Zero(m), next, jacobian);
  }
  return jacobian;
}

// max |mu_i - expected_i| with both sorted as ComputeFloquetMultipliers sorts.
double MultiplierError(const ComplexVector& mu, const Matrix& expected_monodromy) {
  ComplexVector expected = Eigenvalues(expected_monodromy);
  std::sort(expected.data(), expected.data() + expected.size(), [](const auto& a, const auto& b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  if (expected.size() != mu.size()) return INFINITY;
  return (mu - expected).cwiseAbs().maxCoeff();
}

TEST(FloquetMultipliers, ContinuousLtiLoopHasTheEigenvaluesOfExpPJ) {
  ClosedLoopCase c = FloquetLtiCase(0.9);
  const double period = 2.0 * M_PI / 0.9;
  const Matrix expected = (period * FloquetLtiJacobian(c, false)).exp();
  FloquetOptions options;
  options.loop = FloquetLoop::kContinuous;
  options.continuous_integrator.name = "odeint-rk78";
  options.continuous_integrator.rtol = 1e-12;
  options.continuous_integrator.atol = 1e-14;
  const FloquetMultipliers result = ComputeFloquetMultipliers(c, options);
  EXPECT_EQ(result.loop, "continuous");
  EXPECT_NEAR(result.period, period, 1e-13);
  EXPECT_TRUE(result.settled);
  EXPECT_TRUE(result.orbit_found);
  EXPECT_LE(result.residual, options.tolerance);
  // The period map is affine: Newton lands on the orbit in one update.
  EXPECT_LE(result.iterations, 2);
  ASSERT_EQ(result.multipliers.size(), 3);
  // rtol 1e-12 over one period: the monodromy to about 1e-11 of its entries (<= 1).
  EXPECT_LT((result.monodromy - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(MultiplierError(result.multipliers, expected), 1e-10);
  EXPECT_GE(result.moduli[0], result.moduli[1]);
  EXPECT_GE(result.moduli[1], result.moduli[2]);
  // An adaptive loop integrator is the continuous loop under kCaseLoop too.
  c.simulation.loop =
      IntegratorConfig{"odeint-rk78", std::nullopt, std::nullopt, 1e-12, 1e-14, 1000000, true};
  const FloquetMultipliers own = ComputeFloquetMultipliers(c);
  EXPECT_EQ(own.loop, "continuous");
  EXPECT_LT(MultiplierError(own.multipliers, expected), 1e-10);
}

TEST(FloquetMultipliers, EulerLtiLoopHasTheEigenvaluesOfTheStepPower) {
  // P = 10 s = 500 steps of 0.02 s.
  const ClosedLoopCase c = FloquetLtiCase(2.0 * M_PI / 10.0);
  const Matrix step = FloquetLtiJacobian(c, true);
  const Matrix continuous = FloquetLtiJacobian(c, false);
  EXPECT_LT((step - Matrix::Identity(3, 3) - 0.02 * continuous).cwiseAbs().maxCoeff(), 1e-15);
  const FloquetMultipliers result = ComputeFloquetMultipliers(c);
  EXPECT_EQ(result.loop, "euler");
  EXPECT_EQ(result.steps_per_period, 500);
  EXPECT_TRUE(result.orbit_found);
  // 500 products of a matrix of norm ~1: rounding ~ 500 eps.
  const Matrix expected = step.pow(500.0);
  EXPECT_LT((result.monodromy - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(MultiplierError(result.multipliers, expected), 1e-12);
}

TEST(FloquetMultipliers, SampledLtiLoopHasTheEigenvaluesOfTheSamplePower) {
  ClosedLoopCase c = FloquetLtiCase(2.0 * M_PI / 10.0);
  c.simulation.sample_period = 0.05;  // P = 200 samples
  c.simulation.output_step = 0.05;
  const Matrix sample = FloquetLtiJacobian(c, true);
  const FloquetMultipliers result = ComputeFloquetMultipliers(c);
  EXPECT_EQ(result.loop, "sampled");
  EXPECT_EQ(result.steps_per_period, 200);
  EXPECT_TRUE(result.orbit_found);
  EXPECT_LT(MultiplierError(result.multipliers, sample.pow(200.0)), 1e-12);
  // P = 2 pi / 0.9 is no integer number of 0.05 s samples: refused, naming both.
  c.reference = FloquetSine(0.9);
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c); }, "period = 6.98");
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c); }, "sample_period = 0.05");
  FloquetOptions continuous;
  continuous.loop = FloquetLoop::kContinuous;
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c, continuous); }, "loop");
}

TEST(FloquetMultipliers, NonPeriodicReferencesAndBadOptionsAreRefusedByName) {
  ClosedLoopCase c = FloquetLtiCase(0.9);
  c.reference = std::make_shared<const RampReference>(Vector::Zero(1), Vector::Ones(1));
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c); }, "reference");
  c.reference = std::make_shared<const ConstantReference>(Vector::Constant(1, 1.0));
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c); }, "reference");
  c.reference = std::make_shared<const SumReference>(
      std::vector<std::shared_ptr<const Reference>>{FloquetSine(1.0), FloquetSine(M_PI)});
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c); }, "reference");
  // The Euler loop's step 0.02 does not divide 2 pi / 0.9.
  c.reference = FloquetSine(0.9);
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c); }, "step = 0.02");
  FloquetOptions bad;
  bad.max_iterations = 0;
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c, bad); }, "max_iterations");
  bad = FloquetOptions{};
  bad.settling_periods = -1;
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c, bad); }, "settling_periods");
  c.controller.gain = GainSchedule::Ramp(1.0, 4.0, 2.0);
  test::ExpectInvalidArgument([&] { ComputeFloquetMultipliers(c, {}); }, "gain");
}

// Paper Fig. 5: the pendulum follows pi/6 + (pi/8) sin t with T = 0.15; Euler loop steps of
// dt = 2 pi / 629 (~0.01 s, the paper's) so that P = 2 pi is 629 steps.
ClosedLoopCase FloquetPendulumSine(double alpha) {
  ClosedLoopCase c;
  c.label = "pendulum sine floquet alpha " + std::to_string(alpha);
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(Vector::Constant(1, M_PI / 6.0),
                                                          Vector::Constant(1, M_PI / 8.0), 1.0);
  c.predictor.horizon = 0.15;
  c.controller.gain = GainSchedule(alpha);
  c.simulation.loop.step_size = 2.0 * M_PI / 629.0;
  c.simulation.output_step = *c.simulation.loop.step_size;
  c.simulation.t_final = 80.0;
  c.error_window = {0.0, 80.0};
  return c;
}

TEST(FloquetMultipliers, PendulumSineAgreesWithTheLyapunovExponents) {
  // alpha = 20 tracks: the run settles on an attracting orbit, and the largest Lyapunov
  // exponent of the same loop over [20, 60] is log |mu_1| / P within the window's transient
  // term (the log of the Floquet basis' conditioning over 40 s: 0.25 / s is 10 in the log).
  const ClosedLoopCase fast = FloquetPendulumSine(20.0);
  const FloquetMultipliers tracks = ComputeFloquetMultipliers(fast);
  EXPECT_EQ(tracks.steps_per_period, 629);
  EXPECT_TRUE(tracks.settled);
  ASSERT_TRUE(tracks.orbit_found);
  EXPECT_LT(tracks.moduli[0], 1.0);
  const TrackingLyapunovExponents lyapunov = ComputeTrackingLyapunovExponents(fast, {20.0, 60.0});
  ASSERT_FALSE(lyapunov.diverged);
  EXPECT_NEAR(std::log(tracks.moduli[0]) / tracks.period, lyapunov.exponents[0], 0.25);
  // alpha = 1 diverges from (x0, u0) (the settling run leaves the bound); Newton from (x0, u0)
  // finds the orbit near the reference, and it repels: |mu_1| > 1, as the positive largest
  // Lyapunov exponent of the run over [0, 10] says.
  const ClosedLoopCase slow = FloquetPendulumSine(1.0);
  const FloquetMultipliers loses = ComputeFloquetMultipliers(slow);
  EXPECT_FALSE(loses.settled);
  ASSERT_TRUE(loses.orbit_found);
  EXPECT_LE(loses.residual, 1e-9);
  EXPECT_GT(loses.moduli[0], 1.0);
  EXPECT_GT(ComputeTrackingLyapunovExponents(slow, {0.0, 10.0}).exponents[0], 0.0);
}

// A damped pendulum with an input gain that depends on the angle and a nonlinear output: an
// expression plant the toolkit does not ship.
std::shared_ptr<const Plant> FloquetForcedPendulum() {
  ExpressionPlantSpec spec;
  spec.name = "forced-pendulum-with-angle-gain";
  spec.states = {"x1", "x2"};
  spec.inputs = {"u1"};
  spec.parameters = {{"b", 0.4}};
  spec.f = {"x2", "-sin(x1) - b*x2 + u1*(1 + 0.3*x1^2)"};
  spec.h = {"x1 + 0.1*x1*x2"};
  return std::make_shared<const ExpressionPlant>(spec);
}

// z(P) of Simulate's Euler loop from z at t = 0 (the run the linearisation's steps follow).
Vector FloquetSimulatedPeriod(ClosedLoopCase c, const Vector& z, double period) {
  c.x0 = z.head(2);
  c.u0 = z.tail(1);
  c.simulation.t_final = period;
  c.error_window = {0.0, period};
  const ClosedLoopCaseRun run = RunClosedLoopCase(c);
  const Eigen::Index last = run.result.states.rows() - 1;
  EXPECT_NEAR(run.result.time.back(), period, 1e-12);
  Vector end(3);
  end << run.result.states.row(last).transpose(), run.result.inputs.row(last).transpose();
  return end;
}

TEST(FloquetMultipliers, ExpressionPlantOrbitAndMonodromyMatchSimulation) {
  ClosedLoopCase c;
  c.label = "forced pendulum floquet";
  c.plant = FloquetForcedPendulum();
  c.reference = std::make_shared<const SumReference>(std::vector<std::shared_ptr<const Reference>>{
      std::make_shared<const SinusoidReference>(Vector::Constant(1, 0.3),
                                                Vector::Constant(1, 0.2), 1.0),
      std::make_shared<const SinusoidReference>(Vector::Zero(1), Vector::Constant(1, 0.1), 2.0,
                                                0.5)});
  c.predictor.horizon = 0.3;
  c.controller.gain = GainSchedule(4.0);
  c.predictor.lookahead.step_count = 30;
  c.simulation.loop.step_size = 2.0 * M_PI / 400.0;  // P = 2 pi: 400 steps
  c.simulation.output_step = *c.simulation.loop.step_size;
  c.simulation.t_final = 30.0;
  c.error_window = {0.0, 30.0};
  const FloquetMultipliers result = ComputeFloquetMultipliers(c);
  EXPECT_TRUE(result.exact_second_derivatives);
  EXPECT_EQ(result.steps_per_period, 400);
  ASSERT_TRUE(result.orbit_found);
  // The orbit is Simulate's: one period of its loop returns to the start (Newton's residual
  // plus the rounding of 400 steps).
  const Vector z = result.orbit_state;
  EXPECT_LT((FloquetSimulatedPeriod(c, z, result.period) - z).cwiseAbs().maxCoeff(), 1e-8);
  // The monodromy against central differences of Simulate's period map: step 1e-5 gives a
  // truncation error ~1e-10 and rounding ~1e-11 (the map's entries are O(1)).
  Matrix differences(3, 3);
  for (int a = 0; a < 3; ++a) {
    Vector plus = z, minus = z;
    plus[a] += 1e-5;
    minus[a] -= 1e-5;
    differences.col(a) = (FloquetSimulatedPeriod(c, plus, result.period) -
                          FloquetSimulatedPeriod(c, minus, result.period)) / 2e-5;
  }
  EXPECT_LT((result.monodromy - differences).cwiseAbs().maxCoeff(),
            1e-7 * std::max(1.0, differences.cwiseAbs().maxCoeff()));
  // The continuous loop's multipliers (its variational equation) are the limit of the
  // simulated loops': the rk4 loop's differ by O(dt^4) (~(5 dt)^4 per unit time ~ 4e-5 here).
  FloquetOptions continuous;
  continuous.loop = FloquetLoop::kContinuous;
  const FloquetMultipliers flow = ComputeFloquetMultipliers(c, continuous);
  ASSERT_TRUE(flow.orbit_found);
  c.simulation.loop.name = "rk4";
  const FloquetMultipliers rk4 = ComputeFloquetMultipliers(c);
  ASSERT_TRUE(rk4.orbit_found);
  EXPECT_EQ(rk4.loop, "rk4");
  EXPECT_LT((flow.multipliers - rk4.multipliers).cwiseAbs().maxCoeff(), 1e-3 * flow.moduli[0]);
  EXPECT_LT((flow.orbit_state - rk4.orbit_state).cwiseAbs().maxCoeff(), 1e-4);
}

}  // namespace
}  // namespace lookahead
