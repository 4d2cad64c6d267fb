// The loop imperfections of SimulationConfig and ClosedLoopCase for robustness studies: input
// delay and measurement noise in sampled-data mode, model mismatch in both modes; each off by
// default with the run unchanged bit for bit.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "lookahead/control/constant_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/closed_loop_simulator.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

// A sampled-data pendulum tracking case (h = 0.01, the Euler loop's step).
ClosedLoopCase PendulumCase() {
  ClosedLoopCase c;
  c.label = "pendulum";
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(
      Vector::Constant(1, M_PI / 6.0), Vector::Constant(1, M_PI / 8.0), 1.0);
  c.predictor.horizon = 0.2;
  c.controller.gain = GainSchedule(8.0);
  c.simulation.t_final = 5.0;
  c.error_window = {0.0, 5.0};
  c.simulation.sample_period = 0.01;
  return c;
}

TEST(LoopImperfectionsTest, OffByDefaultAndExplicitZeroChangeNothing) {
  const ClosedLoopCase nominal = PendulumCase();
  ClosedLoopCase zero = nominal;
  zero.simulation.measurement_noise = {0.0,
                                       0};  // a seed without noise is refused: it selects nothing
  zero.simulation.input_delay_samples = 0;
  zero.model = nominal.plant;  // the same object: no mismatch
  const ClosedLoopCaseRun a = RunClosedLoopCase(nominal);
  const ClosedLoopCaseRun b = RunClosedLoopCase(zero);
  EXPECT_EQ(a.result.states, b.result.states);
  EXPECT_EQ(a.result.inputs, b.result.inputs);
  EXPECT_EQ(a.metrics.error_integral, b.metrics.error_integral);
}

// x' = u (single integrator): with a delay of d samples the plant moves by h u_{j-d} over
// sample j, u_{j-d} = u0 = 0 for j < d; the recorded input is the controller's u_j.
TEST(LoopImperfectionsTest, InputDelayDrivesThePlantWithTheInputOfDSamplesBefore) {
  constexpr std::size_t kDelay = 3;
  constexpr double kH = 0.01;
  ClosedLoopCase c;
  c.plant = std::make_shared<const LtiPlant>(MakeSingleIntegrator(1));
  c.reference = std::make_shared<const ConstantReference>(Vector::Constant(1, 1.0));
  c.predictor.horizon = 0.5;
  c.simulation.t_final = 1.0;
  c.error_window = {0.0, 1.0};
  c.simulation.sample_period = kH;
  c.simulation.input_delay_samples = static_cast<int>(kDelay);
  const SimulationResult r = RunClosedLoopCase(c).result;
  ASSERT_EQ(r.sample_count(), 101u);
  for (std::size_t j = 0; j + 1 < r.sample_count(); ++j) {
    const double applied =
        j >= kDelay ? r.inputs(static_cast<Eigen::Index>(j - kDelay), 0) : 0.0;
    const double step = r.states(static_cast<Eigen::Index>(j + 1), 0) -
                        r.states(static_cast<Eigen::Index>(j), 0);
    // Euler on x' = u is exact; the difference is rounding of x (|x| <= 1): a few eps.
    EXPECT_NEAR(step, kH * applied, 1e-15) << "sample " << j;
  }
  EXPECT_GT(r.inputs(1, 0), 0.0);  // the controller acts at once; the plant only after 3 h
  EXPECT_EQ(r.states(static_cast<Eigen::Index>(kDelay), 0), 0.0);
}

// The controller sees x_j + sigma N_j: its first rate is InputRate at the noisy x0; the
// recorded state stays the true one; the same seed repeats the run, another seed does not.
TEST(LoopImperfectionsTest, NoiseIsOnTheSampledStateAndSeeded) {
  ClosedLoopCase c = PendulumCase();
  c.simulation.measurement_noise = {0.01, 5};
  const ClosedLoopCaseRun a = RunClosedLoopCase(c);
  const ClosedLoopCaseRun again = RunClosedLoopCase(c);
  EXPECT_EQ(a.result.states, again.result.states);
  c.simulation.measurement_noise.seed = 6;
  const ClosedLoopCaseRun other = RunClosedLoopCase(c);
  EXPECT_NE(a.result.states, other.result.states);

  Predictor predictor(*c.plant, c.predictor);
  NewtonFlowController controller(predictor, *c.reference, c.controller);
  Vector measured(2), rate(1);
  AddMeasurementNoise({0.01, 5}, 0, Vector::Zero(2), measured);
  controller.InputRate(0.0, measured, Vector::Zero(1), rate);
  EXPECT_EQ(a.result.input_rates(0, 0), rate(0));
  EXPECT_EQ(a.result.states(0, 0), 0.0);  // recorded: the true x0
}

// The plant simulated is not the model: the first Euler step moves x by dt f_plant(x0, u0),
// while the controller's rate is the model's.
TEST(LoopImperfectionsTest, ModelMismatchSimulatesThePlantAndPredictsWithTheModel) {
  for (bool sampled : {false, true}) {
    ClosedLoopCase c = PendulumCase();
    if (!sampled) c.simulation.sample_period.reset();
    c.x0 = Vector::Constant(2, 0.3);
    auto plant = std::make_shared<const InvertedPendulumPlant>(1.5, 0.1);
    c.model = c.plant;
    c.plant = plant;
    const SimulationResult r = RunClosedLoopCase(c).result;
    Vector f(2);
    plant->Dynamics(0.0, c.x0, Vector::Zero(1), f);
    EXPECT_NEAR(r.states(1, 0), 0.3 + 0.01 * f(0), 1e-15) << sampled;
    EXPECT_NEAR(r.states(1, 1), 0.3 + 0.01 * f(1), 1e-15) << sampled;

    ClosedLoopCase model_only = c;
    model_only.plant = c.model;
    model_only.model.reset();
    const SimulationResult nominal = RunClosedLoopCase(model_only).result;
    EXPECT_EQ(r.input_rates(0, 0), nominal.input_rates(0, 0)) << sampled;  // same prediction
    EXPECT_NE(r.states(1, 1), nominal.states(1, 1)) << sampled;
  }
}

TEST(LoopImperfectionsTest, BadSettingsAreRefusedByName) {
  const auto message = [](const ClosedLoopCase& c) {
    try {
      RunClosedLoopCase(c);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("(accepted)");
  };
  ClosedLoopCase plain = PendulumCase();
  plain.simulation.sample_period.reset();
  plain.simulation.measurement_noise.standard_deviation = 0.1;
  EXPECT_NE(message(plain).find("measurement_noise.standard_deviation"), std::string::npos);
  plain.simulation.measurement_noise.standard_deviation = 0.0;
  plain.simulation.input_delay_samples = 2;
  EXPECT_NE(message(plain).find("input_delay_samples"), std::string::npos);
  ClosedLoopCase negative = PendulumCase();
  negative.simulation.input_delay_samples = -1;
  EXPECT_NE(message(negative).find("input_delay_samples"), std::string::npos);
  ClosedLoopCase wrong_model = PendulumCase();
  wrong_model.model = std::make_shared<const LtiPlant>(MakeSingleIntegrator(1));
  EXPECT_NE(message(wrong_model).find("model state dimension"), std::string::npos);

  // Simulate itself refuses a plant other than the model unless mismatch is allowed.
  const InvertedPendulumPlant model, other(2.0, 0.2);
  PredictorConfig predictor_config;
  predictor_config.horizon = 1.0;
  Predictor predictor(model, predictor_config);
  const ConstantReference reference(Vector::Constant(1, 0.5));
  NewtonFlowController controller(predictor, reference);
  SimulationConfig config;
  config.t_final = 0.1;
  EXPECT_THROW(Simulate(other, controller, reference, Vector::Zero(2), Vector::Zero(1), config),
               std::invalid_argument);
  config.allow_model_mismatch = true;
  EXPECT_NO_THROW(Simulate(other, controller, reference, Vector::Zero(2), Vector::Zero(1), config));
}

}  // namespace
}  // namespace lookahead
