// IntegralBarrierFilter: the box clip and the one-constraint closed form against the general
// active-set solve, and the closed loop against the barrier's guarantee: with |u| <= u_max
// the input never leaves the box with forward Euler and gamma dt <= 1 (to a rounding of
// u_max), stays within the loop integrator's error of it with RK4, and the law is untouched
// (bit for bit) when the limits are never reached.

#include "lookahead/control/integral_barrier_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "lookahead/control/input_norm_constraint.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/errors.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

// c(x, u) = 1 - x1 - u1 - u2: depends on the state (dc/dx f enters the condition).
class StateInputConstraint final : public InputConstraint {
 public:
  double Value(const VectorConstRef& x, const VectorConstRef& u) const override {
    return 1.0 - x(0) - u(0) - u(1);
  }
  void Gradients(const VectorConstRef&, const VectorConstRef&, VectorRef dc_dx,
                 VectorRef dc_du) const override {
    dc_dx << -1.0, 0.0;
    dc_du << -1.0, -1.0;
  }
  std::string Describe() const override { return "x1 + u1 + u2 <= 1"; }
};

TEST(IntegralBarrierFilterTest, BoxClipsEachRateIntoItsBarrierInterval) {
  InputLimits limits = SymmetricBox((Vector(2) << 1.0, 2.0).finished(), 10.0);
  IntegralBarrierFilter filter(limits, 2, 2);
  const Vector x = Vector::Zero(2), f = Vector::Zero(2);
  const Vector u = (Vector(2) << 0.9, -1.5).finished();
  Vector rate = (Vector(2) << 5.0, -20.0).finished();
  filter.Apply(0.0, x, u, f, rate);
  // v_1 <= gamma (1 - 0.9) = 1; v_2 >= -gamma (-1.5 + 2) = -5.
  EXPECT_NEAR(rate(0), 1.0, 4 * kEps);
  EXPECT_NEAR(rate(1), -5.0, 16 * kEps);
  EXPECT_EQ(filter.last_active_count(), 2);
  Vector inside = (Vector(2) << 0.5, 1.0).finished();
  filter.Apply(0.0, x, u, f, inside);
  EXPECT_EQ(inside, (Vector(2) << 0.5, 1.0).finished());
}

TEST(IntegralBarrierFilterTest, OneConstraintClosedFormEqualsTheActiveSetSolve) {
  const auto constraint = std::make_shared<const StateInputConstraint>();
  InputLimits one;
  one.constraints = {constraint};
  one.gamma = 4.0;
  // The same constraint with a box that never binds goes through the active-set solve.
  InputLimits with_box = one;
  with_box.lower = Vector::Constant(2, -1e6);
  with_box.upper = Vector::Constant(2, 1e6);
  IntegralBarrierFilter closed_form(one, 2, 2), general(with_box, 2, 2);
  const Vector x = (Vector(2) << 0.4, 0.1).finished(), f = (Vector(2) << 0.7, -0.2).finished();
  const Vector u = (Vector(2) << 0.2, 0.3).finished();
  Vector a = (Vector(2) << 3.0, 1.0).finished(), b = a;
  closed_form.Apply(0.0, x, u, f, a);
  general.Apply(0.0, x, u, f, b);
  EXPECT_LE((a - b).norm(), 1e-12);
  // It binds: dc/du v + dc/dx f = -gamma c, i.e. -(v1 + v2) - 0.7 = -4 (1 - 0.4 - 0.5).
  EXPECT_NEAR(-(a(0) + a(1)) - 0.7, -4.0 * 0.1, 1e-12);
}

// c = u - 2 >= 0 needs u' >= gamma (2 - u) while the box u <= 1 allows u' <= gamma (1 - u):
// at u = 0 no rate satisfies both.
class AboveTwo final : public InputConstraint {
 public:
  double Value(const VectorConstRef&, const VectorConstRef& u) const override { return u(0) - 2.0; }
  void Gradients(const VectorConstRef&, const VectorConstRef&, VectorRef dc_dx,
                 VectorRef dc_du) const override {
    dc_dx.setZero();
    dc_du << 1.0;
  }
  std::string Describe() const override { return "u >= 2"; }
};

TEST(IntegralBarrierFilterTest, ConflictingConstraintsAreASolverErrorWithTheTime) {
  InputLimits limits = SymmetricBox(Vector::Constant(1, 1.0), 4.0);
  limits.constraints = {std::make_shared<const AboveTwo>()};
  IntegralBarrierFilter filter(limits, 1, 1);
  Vector rate = Vector::Zero(1);
  try {
    filter.Apply(1.5, Vector::Zero(1), Vector::Zero(1), Vector::Zero(1), rate);
    FAIL() << "no error";
  } catch (const SolverError& error) {
    EXPECT_EQ(error.flag_name(), "INFEASIBLE_INPUT_LIMITS");
    EXPECT_EQ(error.time(), 1.5);
  }
}

// The pendulum-sine case T = 0.2, alpha = 8, whose input reaches about 1.2 unconstrained.
ClosedLoopCase PendulumCase() {
  ClosedLoopCase c;
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(Vector::Constant(1, 0.5236),
                                                          Vector::Constant(1, 0.3927), 1.0);
  c.predictor.horizon = 0.2;
  c.controller.gain = GainSchedule(8.0);
  return c;  // Euler loop dt = 0.01, 10 s
}

TEST(IntegralBarrierFilterTest, EulerLoopNeverLeavesTheBoxWhenGammaDtIsAtMostOne) {
  const double u_max = 0.6;
  const ClosedLoopCaseRun free = RunClosedLoopCase(PendulumCase());
  ASSERT_GT(free.metrics.peak_abs_input, 1.5 * u_max);  // the limit is exceeded without it
  for (double gamma : {20.0, 100.0}) {  // gamma dt = 0.2 and 1
    ClosedLoopCase c = PendulumCase();
    c.controller.input_limits = SymmetricBox(Vector::Constant(1, u_max), gamma);
    const ClosedLoopCaseRun run = RunClosedLoopCase(c);
    ASSERT_FALSE(run.metrics.diverged) << run.result.divergence_reason;
    // u + h gamma (u_max - u) <= u_max in exact arithmetic; 2 roundings of u_max at most.
    EXPECT_LE(run.metrics.peak_abs_input, u_max * (1.0 + 2.0 * kEps)) << gamma;
    EXPECT_GT(run.metrics.peak_abs_input, 0.99 * u_max) << gamma;  // the limit is reached
  }
}

TEST(IntegralBarrierFilterTest, Rk4LoopStaysWithinItsErrorOfTheBox) {
  // The exact flow keeps c' >= -gamma c, so it never leaves the box; the RK4 loop's input
  // deviates from that flow by its global error, estimated by step halving (RK4's error at h is
  // about 16/15 of the difference between the runs at h and h/2; taken as 2x the difference).
  const double u_max = 0.6;
  auto run_with = [&](double dt) {
    ClosedLoopCase c = PendulumCase();
    c.simulation.loop.name = "rk4";
    c.simulation.loop.step_size = dt;
    c.controller.input_limits = SymmetricBox(Vector::Constant(1, u_max), 20.0);
    return RunClosedLoopCase(c);
  };
  const ClosedLoopCaseRun coarse = run_with(0.01), fine = run_with(0.005);
  ASSERT_FALSE(coarse.metrics.diverged);
  const double error_estimate =
      2.0 * (coarse.result.inputs - fine.result.inputs).cwiseAbs().maxCoeff();
  EXPECT_LE(coarse.metrics.peak_abs_input - u_max, error_estimate + 4.0 * kEps);
}

TEST(IntegralBarrierFilterTest, InactiveLimitsLeaveTheLawBitForBit) {
  const ClosedLoopCaseRun free = RunClosedLoopCase(PendulumCase());
  ClosedLoopCase boxed = PendulumCase();
  boxed.controller.input_limits = SymmetricBox(Vector::Constant(1, 100.0), 20.0);
  ClosedLoopCase normed = PendulumCase();
  normed.controller.input_limits.constraints = {
      std::make_shared<const InputNormConstraint>(std::vector<int>{0}, 100.0)};
  for (const ClosedLoopCase& c : {boxed, normed}) {
    const ClosedLoopCaseRun run = RunClosedLoopCase(c);
    EXPECT_EQ(run.result.states, free.result.states);
    EXPECT_EQ(run.result.inputs, free.result.inputs);
  }
}

}  // namespace
}  // namespace lookahead
