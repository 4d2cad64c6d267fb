// Finite-time Lyapunov exponents of the simulated loop (ComputeTrackingLyapunovExponents): on an
// LTI plant with a sinusoidal reference against the QR exponents of its constant step
// Jacobian and log rho / dt; invariance to the recording step; two threads; the pendulum sine
// of paper Fig. 5 across alpha, with simulations on both sides.

#include "lookahead/analysis/tracking_lyapunov.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <thread>

#include "lookahead/analysis/spectral.h"
#include "lookahead/analysis/tracking_linearization.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

ClosedLoopCase LtiSineCase() {
  ClosedLoopCase c;
  c.label = "drag sine";
  c.plant = std::make_shared<const LtiPlant>(MakePositionWithDrag(-0.6));
  c.reference = std::make_shared<const SinusoidReference>(Vector::Constant(1, 0.2),
                                                          Vector::Constant(1, 0.5), 0.9);
  c.predictor.horizon = 0.6;
  c.controller.gain = GainSchedule(4.0);
  c.simulation.loop.step_size = 0.02;
  c.simulation.output_step = 0.02;
  c.simulation.t_final = 40.0;
  c.error_window = {0.0, 40.0};
  return c;
}

// The constant step Jacobian of an LTI loop (any point gives it).
Matrix LtiStepJacobian(const ClosedLoopCase& c) {
  TrackingLinearization linearization(c);
  Vector next(3);
  Matrix jacobian(3, 3);
  linearization.Step(0.0, Vector::Zero(3), next, jacobian);
  return jacobian;
}

TEST(TrackingLyapunov, LtiExponentsAreThoseOfTheConstantStepJacobian) {
  const ClosedLoopCase c = LtiSineCase();
  const TrackingLyapunovExponents result = ComputeTrackingLyapunovExponents(c, {2.0, 12.0});
  EXPECT_EQ(result.steps, 500);
  EXPECT_DOUBLE_EQ(result.window_start, 2.0);
  EXPECT_NEAR(result.window_end, 12.0, 1e-12);
  EXPECT_FALSE(result.diverged);
  const Vector expected = ConstantStepLyapunovExponents(LtiStepJacobian(c), 500, 0.02);
  ASSERT_EQ(result.exponents.size(), 3);
  EXPECT_LT((result.exponents - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GE(result.exponents[0], result.exponents[1]);
  EXPECT_GE(result.exponents[1], result.exponents[2]);
}

TEST(TrackingLyapunov, LtiLargestExponentTendsToTheFixedPointRate) {
  const ClosedLoopCase c = LtiSineCase();
  const double rate = std::log(SpectralRadius(LtiStepJacobian(c))) / 0.02;
  double previous = INFINITY;
  for (const double length : {5.0, 20.0, 40.0}) {
    const double lambda = ComputeTrackingLyapunovExponents(c, {0.0, length}).exponents[0];
    const double error = std::abs(lambda - rate);
    // The transient term: log of the eigenvector basis' conditioning over the window.
    EXPECT_LT(error * length, 5.0) << length;
    EXPECT_LT(error, previous) << length;
    previous = error;
  }
}

TEST(TrackingLyapunov, InvariantToTheOutputStepAndIdenticalOnTwoThreads) {
  ClosedLoopCase c = LtiSineCase();
  c.plant = std::make_shared<const InvertedPendulumPlant>();
  const Vector reference = ComputeTrackingLyapunovExponents(c, {1.0, 6.0}).exponents;
  ClosedLoopCase coarse = c;
  coarse.simulation.output_step = 0.1;
  EXPECT_EQ(ComputeTrackingLyapunovExponents(coarse, {1.0, 6.0}).exponents, reference);
  Vector first, second;
  std::thread a([&] { first = ComputeTrackingLyapunovExponents(c, {1.0, 6.0}).exponents; });
  std::thread b([&] { second = ComputeTrackingLyapunovExponents(c, {1.0, 6.0}).exponents; });
  a.join();
  b.join();
  EXPECT_EQ(first, reference);
  EXPECT_EQ(second, reference);
}

// Paper Fig. 5: the pendulum follows pi/6 + (pi/8) sin t with T = 0.15.
ClosedLoopCase PendulumSine(double alpha) {
  ClosedLoopCase c;
  c.label = "pendulum sine alpha " + std::to_string(alpha);
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(Vector::Constant(1, M_PI / 6.0),
                                                          Vector::Constant(1, M_PI / 8.0), 1.0);
  c.predictor.horizon = 0.15;
  c.controller.gain = GainSchedule(alpha);
  c.simulation.t_final = 20.0;
  c.error_window = {0.0, 20.0};
  return c;
}

TEST(TrackingLyapunov, PendulumSineLargestExponentChangesSignBetweenAlpha1And20) {
  const TrackingLyapunovExponents slow = ComputeTrackingLyapunovExponents(PendulumSine(1.0),
                                                                          {0.0, 10.0});
  const TrackingLyapunovExponents fast = ComputeTrackingLyapunovExponents(PendulumSine(20.0),
                                                                          {0.0, 10.0});
  ASSERT_GT(slow.exponents.size(), 0);
  EXPECT_GT(slow.exponents[0], 0.0);
  EXPECT_LT(fast.exponents[0], 0.0);
  EXPECT_FALSE(fast.diverged);
  // The simulations agree: alpha = 1 leaves the reference, alpha = 20 tracks it.
  const ClosedLoopCaseRun slow_run = RunClosedLoopCase(PendulumSine(1.0));
  const ClosedLoopCaseRun fast_run = RunClosedLoopCase(PendulumSine(20.0));
  EXPECT_GT(slow_run.metrics.max_abs_output, 1e3);
  EXPECT_LT(fast_run.metrics.mean_abs_error, 0.05);
}

TEST(TrackingLyapunov, BadWindowsAreRefusedByName) {
  const ClosedLoopCase c = LtiSineCase();
  EXPECT_THROW(ComputeTrackingLyapunovExponents(c, {-1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(ComputeTrackingLyapunovExponents(c, {2.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(ComputeTrackingLyapunovExponents(c, {0.0, 41.0}), std::invalid_argument);
  EXPECT_THROW(ComputeTrackingLyapunovExponents(c, {1.0, 1.01}), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
