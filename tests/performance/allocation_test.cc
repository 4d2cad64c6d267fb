// No heap allocation per lookahead evaluation or per loop step with the fixed-step integrators.
// This executable links test_utilities/allocation_counter, which replaces malloc,
// calloc, realloc and free, so it counts every allocation: operator new (which calls malloc) as
// well as Eigen's dynamic matrices (which call malloc directly). Each test warms up once (first
// use may size scratch), then requires zero allocations over N more evaluations or steps.

#include <gtest/gtest.h>

#include <string>

#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/integrators/euler_integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_system.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/allocation_counter.h"

namespace lookahead {
namespace {

constexpr int kEvaluations = 50;

// Self-check of the counter: a dynamic Eigen vector and a std::string must be seen.
TEST(AllocationTest, CounterSeesEigenAndOperatorNew) {
  const long before = test::AllocationCount();
  {
    Vector v(1000);
    v.setZero();
    std::string s(100, 'x');
    test::Escape(v.data());
    test::Escape(s.data());
    EXPECT_EQ(v.size() + static_cast<Eigen::Index>(s.size()), 1100);
  }
  EXPECT_GE(test::AllocationCount() - before, 2);
}

PredictorConfig LookaheadConfig(const std::string& integrator, const std::string& method) {
  PredictorConfig config;
  config.horizon = 0.15;
  config.lookahead.name = integrator;
  config.lookahead.step_count = 100;
  config.derivative_method = method;
  return config;
}

// Allocations over kEvaluations predictions after one warm-up call.
long PredictionAllocations(const Plant& plant, const PredictorConfig& config,
                           bool with_state_jacobian) {
  Predictor predictor(plant, config);
  const Vector x = Vector::Constant(plant.state_dimension(), 0.1);
  const Vector u = Vector::Constant(plant.input_dimension(), 0.2);
  predictor.Predict(0.0, x, u, with_state_jacobian);
  const long before = test::AllocationCount();
  for (int i = 0; i < kEvaluations; ++i) predictor.Predict(0.01 * i, x, u, with_state_jacobian);
  return test::AllocationCount() - before;
}

class LookaheadAllocationTest : public ::testing::TestWithParam<std::string> {};

TEST_P(LookaheadAllocationTest, PredictionsDoNotAllocate) {
  const InvertedPendulumPlant pendulum;
  const LtiPlant lti4 = MakeRandomStableLti(4, 2, 7u);
  const LtiPlant lti6 = MakeRandomStableLti(6, 3, 11u);  // beyond the fixed-size fast path
  for (const char* method : {"integrator", "finite-difference"}) {
    for (const bool with_state_jacobian : {false, true}) {
      const PredictorConfig config = LookaheadConfig(GetParam(), method);
      EXPECT_EQ(PredictionAllocations(pendulum, config, with_state_jacobian), 0)
          << "pendulum " << method << " dg/dx " << with_state_jacobian;
      EXPECT_EQ(PredictionAllocations(lti4, config, with_state_jacobian), 0)
          << "lti4 " << method << " dg/dx " << with_state_jacobian;
      EXPECT_EQ(PredictionAllocations(lti6, config, with_state_jacobian), 0)
          << "lti6 " << method << " dg/dx " << with_state_jacobian;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(FixedStepIntegrators, LookaheadAllocationTest,
                         ::testing::Values("euler", "rk4", "odeint-rk4"));

// The closed loop of the pendulum_sine case: kEvaluations Euler loop steps (one Advance per
// step, as Simulate's per-interval calls) after a warm-up step, for each lookahead integrator.
TEST(AllocationTest, ClosedLoopEulerStepsDoNotAllocate) {
  const InvertedPendulumPlant plant;
  const SinusoidReference reference(Vector::Constant(1, 0.5), Vector::Constant(1, 0.4), 1.0);
  for (const char* integrator : {"euler", "rk4", "odeint-rk4"}) {
    Predictor predictor(plant, LookaheadConfig(integrator, "integrator"));
    ControllerConfig controller_config;
    controller_config.gain = GainSchedule(20.0);
    NewtonFlowController controller(predictor, reference, controller_config);
    const ClosedLoopSystem system(controller);
    FixedStepSettings one_step;
    one_step.step_count = 1;
    EulerIntegrator loop(one_step);
    Vector z = Vector::Zero(3);
    const Vector no_input(0);
    loop.Advance(system, 0.0, 0.01, no_input, z);
    const long before = test::AllocationCount();
    for (int i = 1; i <= kEvaluations; ++i) {
      loop.Advance(system, 0.01 * i, 0.01 * (i + 1), no_input, z);
    }
    EXPECT_EQ(test::AllocationCount() - before, 0) << integrator;
    EXPECT_TRUE(z.allFinite()) << integrator;
  }
}

// One Advance over many loop steps (Simulate's whole-interval call) allocates nothing either.
TEST(AllocationTest, ClosedLoopLongAdvanceDoesNotAllocate) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 7u);
  const SinusoidReference reference(Vector::Constant(2, 0.5), Vector::Constant(2, 0.4), 1.0);
  Predictor predictor(plant, LookaheadConfig("euler", "integrator"));
  NewtonFlowController controller(predictor, reference);
  const ClosedLoopSystem system(controller);
  FixedStepSettings settings;
  settings.step_size = 0.01;
  EulerIntegrator loop(settings);
  Vector z = Vector::Zero(6);
  const Vector no_input(0);
  loop.Advance(system, 0.0, 0.01, no_input, z);
  const long before = test::AllocationCount();
  loop.Advance(system, 0.01, 0.01 * (kEvaluations + 1), no_input, z);
  EXPECT_EQ(test::AllocationCount() - before, 0);
  EXPECT_TRUE(z.allFinite());
}

}  // namespace
}  // namespace lookahead
