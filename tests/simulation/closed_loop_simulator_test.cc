// Closed-loop simulation: Lemma 2 and the paper's ramp case, integrator versus analytic
// derivatives, the Euler loop by hand, sampled-data mode, divergence and bad input.

#include "lookahead/simulation/closed_loop_simulator.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/interruption.h"
#include "lookahead/simulation/closed_loop_system.h"
#include "lookahead/simulation/metrics.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

PredictorConfig Lookahead(const std::string& integrator, int steps, double T,
                          const std::string& method = "integrator") {
  PredictorConfig config;
  config.horizon = T;
  config.lookahead.name = integrator;
  config.lookahead.step_count = steps;
  config.derivative_method = method;
  return config;
}

SimulationConfig RunConfig(const std::string& loop, double dt, double t_final, double output_step) {
  SimulationConfig config;
  config.t_final = t_final;
  config.output_step = output_step;
  config.loop.name = loop;
  config.loop.step_size = dt;
  return config;
}

ControllerConfig Gain(double alpha) {
  ControllerConfig config;
  config.gain = GainSchedule(alpha);
  return config;
}

std::string InvalidArgumentMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(no std::invalid_argument)";
}

// Lemma 2: Phi_T Hurwitz (Proposition 2: T = 1 > 1 / (alpha - a) = 0.5) => a constant target is
// tracked. The equilibrium (x1, x2, u) = (r, 0, 0) is exact for the RK4 lookahead and loop
// (f = 0 there), so the error decays to rounding; the slowest closed-loop mode of Phi_T decays
// like e^{-0.25 t} or faster (spectral abscissa checked below; it is about -0.29), leaving about
// e^{-20} ~ 2e-9 of the unit initial error after 80 s, times a modal constant of order 1:
// under the 1e-6 of the task with a margin of 100. (60 s would leave ~1e-7, too close.)
TEST(ClosedLoopSimulatorTest, LemmaTwoConstantTargetIsTracked) {
  ASSERT_TRUE(PositionExampleIsStable(-1.0, 1.0, 1.0));
  ASSERT_LT(SpectralAbscissa(PositionExampleClosedLoopMatrix(-1.0, 1.0, 1.0)), -0.25);
  const LtiPlant plant = MakePositionWithDrag(-1.0, 0.0);
  Predictor predictor(plant, Lookahead("rk4", 100, 1.0));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  const SimulationResult result = Simulate(plant, controller, reference, Vector::Zero(2),
                                           Vector::Zero(1), RunConfig("rk4", 0.01, 80.0, 0.1));
  ASSERT_FALSE(result.diverged) << result.divergence_reason;
  EXPECT_EQ(result.time.back(), 80.0);
  ASSERT_EQ(result.sample_count(), 801u);
  EXPECT_LT(std::abs(result.outputs(800, 0) - 1.0), 1e-6);
  EXPECT_LT(std::abs(result.inputs(800, 0)), 1e-6);
  EXPECT_GT(result.lookahead.calls, 0);
  EXPECT_EQ(result.loop.steps, 8000);  // 10 RK4 steps of 0.01 per output interval
}

// The paper's Fig. 2 case T = 1: in ramp coordinates (Eq. 26, r = 2) the target 0 means x1 ->
// 0 (position tracks 2 t). Equilibrium (0, 2, 2) is exact; same decay as above.
TEST(ClosedLoopSimulatorTest, PaperRampCaseTracks) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  Predictor predictor(plant, Lookahead("rk4", 100, 1.0));
  const ConstantReference reference(Vector::Constant(1, 0.0));
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  const SimulationResult result = Simulate(plant, controller, reference, Vector::Zero(2),
                                           Vector::Zero(1), RunConfig("rk4", 0.01, 80.0, 0.5));
  ASSERT_FALSE(result.diverged) << result.divergence_reason;
  const Eigen::Index last = static_cast<Eigen::Index>(result.sample_count()) - 1;
  EXPECT_LT(std::abs(result.states(last, 0)), 1e-6);
  EXPECT_NEAR(result.states(last, 1), 2.0, 1e-6);  // velocity = ramp slope
  EXPECT_NEAR(result.inputs(last, 0), 2.0, 1e-6);  // u balances the drag a v = -2
}

// Integrator (RK4, N = 1000 lookahead steps) versus analytic derivatives along a closed loop.
// The lookahead error of RK4 is about T (|lambda| h)^4 / 120 with h = T / N, below 1e-13 for
// these plants, so the two vector fields differ by ~1e-13 and, the loop being stable (checked),
// so do the trajectories; 1e-9 is the task's bound. To show that 1e-9 resolves a real
// difference, a coarse Euler lookahead (100 steps, error ~1e-2) must differ by more than 1e-4.
TEST(ClosedLoopSimulatorTest, IntegratorAndAnalyticGiveTheSameTrajectory) {
  struct Case {
    LtiPlant plant;
    double T;
    double alpha;
    Vector offset;
    Vector amplitude;
  };
  const std::vector<Case> cases = {
      {MakePositionWithDrag(-1.0, 2.0), 1.0, 1.0, Vector::Constant(1, 0.5),
       Vector::Constant(1, 0.3)},
      {MakeRandomStableLti(4, 2, 5u), 2.0, 2.0, (Vector(2) << 1.0, -1.0).finished(),
       (Vector(2) << 0.5, 0.2).finished()},
  };
  for (const Case& c : cases) {
    ASSERT_TRUE(IsHurwitz(LtiClosedLoopMatrix(c.plant, c.T, c.alpha))) << c.plant.name();
    const SinusoidReference reference(c.offset, c.amplitude, 1.0);
    const int n = c.plant.state_dimension();
    const int k = c.plant.input_dimension();
    auto run = [&](const PredictorConfig& lookahead) {
      Predictor predictor(c.plant, lookahead);
      NewtonFlowController controller(predictor, reference, Gain(c.alpha));
      return Simulate(c.plant, controller, reference, Vector::Zero(n), Vector::Zero(k),
                      RunConfig("rk4", 0.01, 10.0, 0.1));
    };
    const SimulationResult integrator = run(Lookahead("rk4", 1000, c.T));
    const SimulationResult analytic = run(Lookahead("rk4", 1000, c.T, "analytic"));
    const SimulationResult coarse = run(Lookahead("euler", 100, c.T));
    ASSERT_FALSE(integrator.diverged || analytic.diverged || coarse.diverged);
    const double scale = std::max(1.0, analytic.states.cwiseAbs().maxCoeff());
    EXPECT_LT((integrator.states - analytic.states).cwiseAbs().maxCoeff(), 1e-9 * scale)
        << c.plant.name();
    EXPECT_LT((integrator.inputs - analytic.inputs).cwiseAbs().maxCoeff(), 1e-9 * scale)
        << c.plant.name();
    EXPECT_GT((coarse.states - analytic.states).cwiseAbs().maxCoeff(), 1e-4) << c.plant.name();
    EXPECT_EQ(analytic.lookahead.calls, 0);
  }
}

// The paper's loop by hand: position example y' = v, v' = -v + u (a = -1), r = 1, T = 1, Euler
// lookahead with 2 steps (h = 0.5), Euler loop dt = 0.01, x0 = 0, u0 = 0.
// Lookahead: xi1 = x1 + 0.5 x2, xi2 = x2 + 0.5 (-x2 + u) = 0.5 x2 + 0.5 u, then
//   g = xi1 + 0.5 xi2 = x1 + 0.75 x2 + 0.25 u, dg/du = 0.25, u' = 4 (1 - g).
// n = 0: f = (0, 0), u' = 4          -> x = (0, 0),            u = 0.04
// n = 1: f = (0, 0.04), g = 0.01, u' = 3.96     -> x = (0, 0.0004), u = 0.0796
// n = 2: f = (0.0004, 0.0792), g = 0.0003 + 0.0199 = 0.0202, u' = 3.9192
//                                    -> x = (0.000004, 0.001192), u = 0.118792
TEST(ClosedLoopSimulatorTest, EulerLoopReproducesStepsByHand) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 0.0);
  Predictor predictor(plant, Lookahead("euler", 2, 1.0));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  const SimulationResult result = Simulate(plant, controller, reference, Vector::Zero(2),
                                           Vector::Zero(1), RunConfig("euler", 0.01, 0.03, 0.01));
  ASSERT_EQ(result.sample_count(), 4u);
  const double expected_x1[] = {0.0, 0.0, 0.0, 0.000004};
  const double expected_x2[] = {0.0, 0.0, 0.0004, 0.001192};
  const double expected_u[] = {0.0, 0.04, 0.0796, 0.118792};
  const double expected_rate[] = {4.0, 3.96, 3.9192};
  for (int i = 0; i < 4; ++i) {
    // A handful of roundings on values <= 4: 1e-15 absolute.
    EXPECT_NEAR(result.states(i, 0), expected_x1[i], 1e-15) << "step " << i;
    EXPECT_NEAR(result.states(i, 1), expected_x2[i], 1e-15) << "step " << i;
    EXPECT_NEAR(result.inputs(i, 0), expected_u[i], 1e-15) << "step " << i;
    if (i < 3) {
      EXPECT_NEAR(result.input_rates(i, 0), expected_rate[i], 1e-14) << "step " << i;
    }
  }
  EXPECT_DOUBLE_EQ(result.time[3], 0.03);
}

// Sampled-data mode with h equal to the Euler loop step performs the same arithmetic as the
// plain Euler loop (x += h f(x_n, u_n), u += h u'_n on the same time grid), so the two agree to
// a few eps (it is bitwise equal when, as here, the output step is h too, so the two time grids
// are the same numbers). The pendulum_sine setting (T = 2) over 10 s.
TEST(ClosedLoopSimulatorTest, SampledDataWithLoopStepMatchesPlainEuler) {
  const InvertedPendulumPlant plant;
  Predictor predictor(plant, Lookahead("euler", 100, 2.0));
  const SinusoidReference reference(Vector::Constant(1, M_PI / 6.0),
                                    Vector::Constant(1, M_PI / 8.0), 1.0);
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  SimulationConfig config = RunConfig("euler", 0.01, 10.0, 0.01);
  const SimulationResult plain =
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), config);
  config.sample_period = 0.01;
  const SimulationResult sampled =
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), config);
  ASSERT_EQ(plain.sample_count(), sampled.sample_count());
  ASSERT_EQ(plain.sample_count(), 1001u);
  for (std::size_t i = 0; i < plain.sample_count(); ++i) {
    EXPECT_EQ(plain.time[i], sampled.time[i]);
  }
  const double scale = std::max(1.0, plain.states.cwiseAbs().maxCoeff());
  EXPECT_LE((plain.states - sampled.states).cwiseAbs().maxCoeff(), 4.0 * kEps * scale);
  EXPECT_LE((plain.inputs - sampled.inputs).cwiseAbs().maxCoeff(),
            4.0 * kEps * std::max(1.0, plain.inputs.cwiseAbs().maxCoeff()));
  EXPECT_EQ(plain.loop.steps, 1000);
  EXPECT_EQ(plain.loop.steps, sampled.loop.steps);
}

// Sampled-data mode holds u over the sample: with a larger h the plant sees a staircase input.
// The plant is integrated by the loop integrator (steps of 0.01 inside h = 0.05).
TEST(ClosedLoopSimulatorTest, SampledDataHoldsTheInput) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 0.0);
  Predictor predictor(plant, Lookahead("rk4", 100, 1.0));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  SimulationConfig config = RunConfig("rk4", 0.01, 20.0, 0.1);
  config.sample_period = 0.05;
  const SimulationResult result =
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), config);
  ASSERT_FALSE(result.diverged);
  ASSERT_EQ(result.sample_count(), 201u);
  // 400 samples of 5 RK4 steps each.
  EXPECT_EQ(result.loop.steps, 2000);
  // Still tracks (Phi_T is Hurwitz and h is small against its time constants).
  EXPECT_LT(std::abs(result.outputs(200, 0) - 1.0), 1e-2);
}

// pendulum_sine with T = 0.15, alpha = 1 is unstable; the paper reports about 1e21 at t = 35.
// With the default bound (1e100) that is recorded data, not a divergence; with a bound of 1e3
// the run stops with a divergence time inside the run.
TEST(ClosedLoopSimulatorTest, UnstablePendulumGrowsButIsNotDivergedByDefault) {
  const InvertedPendulumPlant plant;
  Predictor predictor(plant, Lookahead("euler", 100, 0.15));
  const SinusoidReference reference(Vector::Constant(1, M_PI / 6.0),
                                    Vector::Constant(1, M_PI / 8.0), 1.0);
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  SimulationConfig config = RunConfig("euler", 0.01, 35.0, 0.01);
  const SimulationResult grown =
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), config);
  EXPECT_FALSE(grown.diverged) << grown.divergence_reason;
  EXPECT_TRUE(std::isnan(grown.divergence_time));
  EXPECT_EQ(grown.time.back(), 35.0);
  const double max_output = grown.outputs.cwiseAbs().maxCoeff();
  // The paper's order of magnitude, 1e21, within a few decades (its figure is read off a plot).
  EXPECT_GT(max_output, 1e17);
  EXPECT_LT(max_output, 1e25);

  config.divergence_bound = 1e3;
  const SimulationResult stopped =
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), config);
  EXPECT_TRUE(stopped.diverged);
  EXPECT_GT(stopped.divergence_time, 0.0);
  EXPECT_LT(stopped.divergence_time, 35.0);
  EXPECT_NE(stopped.divergence_reason.find("divergence_bound"), std::string::npos)
      << stopped.divergence_reason;
  EXPECT_LE(stopped.states.cwiseAbs().maxCoeff(), 1e3);
  EXPECT_LT(stopped.time.back(), stopped.divergence_time);
  const TrackingMetrics metrics = ComputeMetrics(stopped, {5.0, 35.0});
  EXPECT_TRUE(metrics.diverged);
  EXPECT_EQ(metrics.error_integral, std::numeric_limits<double>::infinity());
}

// A plant that produces NaN once its state passes 0.5: x' = u, y = x.
class PoisonedIntegrator final : public Plant {
 public:
  std::string name() const override { return "poisoned-integrator"; }
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 1; }
  void Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot(0) = x(0) > 0.5 ? std::numeric_limits<double>::quiet_NaN() : u(0);
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double /*t*/, const VectorConstRef& /*x*/, const VectorConstRef& /*u*/,
                         MatrixRef dfdx, MatrixRef dfdu) const override {
    dfdx(0, 0) = 0.0;
    dfdu(0, 0) = 1.0;
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { y(0) = x(0); }
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& /*x*/, MatrixRef dhdx) const override {
    dhdx(0, 0) = 1.0;
  }
};

TEST(ClosedLoopSimulatorTest, NaNFromThePlantIsReportedAsDivergence) {
  const PoisonedIntegrator plant;
  Predictor predictor(plant, Lookahead("euler", 10, 0.2));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  for (const char* loop : {"euler", "rk4"}) {
    const SimulationResult result = Simulate(plant, controller, reference, Vector::Zero(1),
                                             Vector::Zero(1), RunConfig(loop, 0.01, 20.0, 0.01));
    EXPECT_TRUE(result.diverged) << loop;
    EXPECT_GT(result.divergence_time, 0.0) << loop;
    EXPECT_LT(result.divergence_time, 20.0) << loop;
    EXPECT_FALSE(result.divergence_reason.empty()) << loop;
    EXPECT_TRUE(result.states.allFinite()) << loop;
  }
}

// A lookahead that fails inside [t, t + T] stops the run at the loop time t
// of the prediction, not at the lookahead's internal time (which was reported as t + T).
TEST(ClosedLoopSimulatorTest, LookaheadSolverErrorIsReportedAtTheLoopTime) {
  const PoisonedIntegrator plant;
  Predictor predictor(plant, Lookahead("euler", 10, 0.5));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  const SimulationResult result = Simulate(plant, controller, reference, Vector::Zero(1),
                                           Vector::Zero(1), RunConfig("euler", 0.01, 5.0, 0.01));
  ASSERT_TRUE(result.diverged);
  ASSERT_NE(result.divergence_reason.find("in the lookahead from t = "), std::string::npos)
      << result.divergence_reason;
  // The failing prediction was made at the last recorded sample (its rate is NaN).
  EXPECT_EQ(result.divergence_time, result.time.back());
  EXPECT_TRUE(std::isnan(result.input_rates(result.input_rates.rows() - 1, 0)));
  EXPECT_LT(result.divergence_time, 5.0 - 0.5);
}

// An installed interruption check that asks to stop ends the run with InterruptedError at the
// time reached, in plain and sampled-data mode; it is never reported as a divergence.
TEST(ClosedLoopSimulatorTest, AnInterruptionStopsTheRunAsInterruptedNotDiverged) {
  const InvertedPendulumPlant plant(1.0, 0.2);
  Predictor predictor(plant, Lookahead("euler", 10, 0.2));
  const ConstantReference reference(Vector::Constant(1, 0.3));
  NewtonFlowController controller(predictor, reference, Gain(5.0));
  for (const bool sampled : {false, true}) {
    SimulationConfig config = RunConfig("euler", 0.01, 1000.0, 0.01);
    if (sampled) config.sample_period = 0.01;
    int calls = 0;
    const ScopedInterruptionCheck scope([&] { return ++calls == 20; },
                                        std::chrono::nanoseconds(0));
    try {
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), config);
      ADD_FAILURE() << "the run was not interrupted";
    } catch (const InterruptedError& error) {
      EXPECT_EQ(std::string(error.what()).rfind("Simulate: interrupted at t = 0.19", 0), 0)
          << error.what();
    }
    EXPECT_EQ(calls, 20);  // one poll per interval, none after the stop
  }
}

// A loop step longer than the recording step is taken as asked (it was one
// step of output_step); the recording step becomes that step, and the result says so.
TEST(ClosedLoopSimulatorTest, LoopStepLongerThanTheRecordingStepIsTaken) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 0.0);
  Predictor predictor(plant, Lookahead("euler", 10, 0.5));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(2.0));
  const SimulationResult coarse = Simulate(plant, controller, reference, Vector::Zero(2),
                                           Vector::Zero(1), RunConfig("euler", 0.05, 1.0, 0.01));
  EXPECT_EQ(coarse.loop.steps, 20);
  EXPECT_EQ(coarse.output_step, 0.05);
  EXPECT_EQ(coarse.loop_step_size, 0.05);
  ASSERT_EQ(coarse.sample_count(), 21u);
  // The same as recording at the loop step directly: bit for bit.
  const SimulationResult direct = Simulate(plant, controller, reference, Vector::Zero(2),
                                           Vector::Zero(1), RunConfig("euler", 0.05, 1.0, 0.05));
  EXPECT_EQ(coarse.time, direct.time);
  EXPECT_EQ(coarse.states, direct.states);
  // A step that does not divide the recording step: recorded every 3 steps of 0.003.
  const SimulationResult fine = Simulate(plant, controller, reference, Vector::Zero(2),
                                         Vector::Zero(1), RunConfig("euler", 0.003, 0.9, 0.01));
  EXPECT_NEAR(fine.output_step, 0.009, 1e-17);
  EXPECT_EQ(fine.loop.steps, 300);
  EXPECT_EQ(fine.sample_count(), 101u);
}

// Steps longer than the run, and steps so small that their count
// overflows (it was cast to int: "step_count = -2147483648"), are refused by name.
TEST(ClosedLoopSimulatorTest, LoopStepsOutOfRangeAreRefusedByName) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 0.0);
  Predictor predictor(plant, Lookahead("euler", 10, 0.5));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(2.0));
  auto run = [&](double dt, double output_step) {
    return InvalidArgumentMessage([&] {
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1),
               RunConfig("euler", dt, 1.0, output_step));
    });
  };
  EXPECT_NE(run(100.0, 0.01).find("loop.step_size = 100; must be <= t_final - t_initial = 1"),
            std::string::npos);
  const std::string tiny = run(1e-12, 0.01);
  EXPECT_NE(tiny.find("loop.step_size = 1e-12"), std::string::npos) << tiny;
  EXPECT_NE(tiny.find("at most 2147483647 steps"), std::string::npos) << tiny;
  EXPECT_NE(run(0.01, 1e-9).find("output_step = 1e-09; must be at most 1e+08 samples"),
            std::string::npos);
}

// The default loop (Euler, dt = 0.01) does not collide with the other way of
// saying its step: setting only step_count is accepted (it threw "step_size must be unset").
TEST(ClosedLoopSimulatorTest, LoopStepCountAloneIsAcceptedAndDefaultIsThePaperStep) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 0.0);
  Predictor predictor(plant, Lookahead("euler", 10, 0.5));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(2.0));
  SimulationConfig by_count;
  by_count.t_final = 1.0;
  by_count.loop.step_count = 5;
  const SimulationResult counted =
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), by_count);
  EXPECT_EQ(counted.loop.steps, 500);
  EXPECT_TRUE(std::isnan(counted.loop_step_size));

  SimulationConfig by_default;
  by_default.t_final = 1.0;
  const SimulationResult defaulted =
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), by_default);
  SimulationConfig paper = by_default;
  paper.loop = PaperLoopIntegratorConfig();
  const SimulationResult explicit_paper =
      Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), paper);
  EXPECT_EQ(defaulted.loop_step_size, kDefaultLoopStep);
  EXPECT_EQ(defaulted.states, explicit_paper.states);
}

// Plain mode records the input rate from the loop's own evaluation at the
// sample (Euler's only stage, RK4's k1) instead of one more lookahead per sample (it ran
// 15001 lookaheads for 3000 RK4 steps); the rates are the same numbers, bit for bit.
TEST(ClosedLoopSimulatorTest, InputRateComesFromTheLoopsOwnEvaluations) {
  const InvertedPendulumPlant plant(1.0, 0.2);
  Predictor predictor(plant, Lookahead("euler", 20, 0.2));
  const SinusoidReference reference(Vector::Constant(1, 0.5), Vector::Constant(1, 0.3), 1.0);
  NewtonFlowController controller(predictor, reference, Gain(8.0));
  for (const char* loop : {"euler", "rk4"}) {
    const SimulationResult result = Simulate(plant, controller, reference, Vector::Zero(2),
                                             Vector::Zero(1), RunConfig(loop, 0.01, 3.0, 0.01));
    ASSERT_FALSE(result.diverged) << result.divergence_reason;
    const long long steps = 300;
    const long long stages = std::string(loop) == "euler" ? 1 : 4;
    EXPECT_EQ(result.lookahead.calls, stages * steps + 1) << loop << ": the last sample's only";
    Vector rate(1);
    for (Eigen::Index i = 0; i < result.inputs.rows(); i += 37) {
      controller.InputRate(result.time[static_cast<std::size_t>(i)],
                           result.states.row(i).transpose(), result.inputs.row(i).transpose(),
                           rate);
      EXPECT_EQ(result.input_rates(i, 0), rate(0)) << loop << " sample " << i;
    }
  }
}

// The closed-loop vector field at (x, u) is (f(x, u), u'(t, x, u)): Euler on it uses x_n, u_n.
TEST(ClosedLoopSystemTest, DynamicsStacksPlantAndControllerAndPropagatesNaN) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 0.0);
  Predictor predictor(plant, Lookahead("euler", 2, 1.0));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  const ClosedLoopSystem system(controller);
  EXPECT_EQ(system.state_dimension(), 3);
  EXPECT_EQ(system.input_dimension(), 0);
  Vector zdot(3);
  system.Dynamics(0.0, (Vector(3) << 0.0, 0.0004, 0.0796).finished(), Vector(0), zdot);
  // Hand values of step n = 2 above.
  EXPECT_NEAR(zdot(0), 0.0004, 1e-16);
  EXPECT_NEAR(zdot(1), 0.0792, 1e-16);
  EXPECT_NEAR(zdot(2), 3.9192, 1e-14);
  system.Dynamics(0.0, (Vector(3) << 0.0, std::nan(""), 0.0).finished(), Vector(0), zdot);
  EXPECT_TRUE(zdot.array().isNaN().all());
}

TEST(ClosedLoopSimulatorTest, RejectsBadInput) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 0.0);
  Predictor predictor(plant, Lookahead("euler", 10, 1.0));
  const ConstantReference reference(Vector::Constant(1, 1.0));
  NewtonFlowController controller(predictor, reference, Gain(1.0));
  const SimulationConfig good = RunConfig("euler", 0.01, 1.0, 0.01);
  auto message = [&](const SimulationConfig& config, const Vector& x0, const Vector& u0) {
    return InvalidArgumentMessage(
        [&] { Simulate(plant, controller, reference, x0, u0, config); });
  };
  EXPECT_NE(message(good, Vector::Zero(3), Vector::Zero(1)).find("x0"), std::string::npos);
  EXPECT_NE(message(good, Vector::Zero(2), Vector::Zero(2)).find("u0"), std::string::npos);
  SimulationConfig bad = good;
  bad.t_final = 0.0;
  EXPECT_NE(message(bad, Vector::Zero(2), Vector::Zero(1)).find("t_final"), std::string::npos);
  bad = good;
  bad.output_step = -0.1;
  EXPECT_NE(message(bad, Vector::Zero(2), Vector::Zero(1)).find("output_step"),
            std::string::npos);
  bad = good;
  bad.sample_period = 0.03;  // 0.01 is not a multiple of 0.03
  EXPECT_NE(message(bad, Vector::Zero(2), Vector::Zero(1)).find("output_step"),
            std::string::npos);
  bad = good;
  bad.divergence_bound = 0.0;
  EXPECT_NE(message(bad, Vector::Zero(2), Vector::Zero(1)).find("divergence_bound"),
            std::string::npos);
  bad = good;
  bad.loop.name = "leapfrog";
  EXPECT_NE(message(bad, Vector::Zero(2), Vector::Zero(1)).find("leapfrog"), std::string::npos);
  // A reference other than the controller's.
  const ConstantReference other(Vector::Constant(1, 2.0));
  const std::string wrong_reference = InvalidArgumentMessage(
      [&] { Simulate(plant, controller, other, Vector::Zero(2), Vector::Zero(1), good); });
  EXPECT_NE(wrong_reference.find("reference"), std::string::npos) << wrong_reference;
  const LtiPlant other_plant = MakePositionWithDrag(-1.0, 0.0);
  const std::string wrong_plant = InvalidArgumentMessage(
      [&] { Simulate(other_plant, controller, reference, Vector::Zero(2), Vector::Zero(1), good); });
  EXPECT_NE(wrong_plant.find("plant"), std::string::npos) << wrong_plant;
}

}  // namespace
}  // namespace lookahead
