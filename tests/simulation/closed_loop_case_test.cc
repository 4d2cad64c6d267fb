// RunClosedLoopCase and ErrorWindowOf on a plant the toolkit does not ship (the Duffing
// oscillator of test_utilities): the composed settings structs reach the run as they are set.
// ValidateClosedLoopCase has its own file (validate_closed_loop_case_test.cc).

#include "lookahead/simulation/closed_loop_case.h"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>

#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/simulation/closed_loop_simulator.h"
#include "test_utilities/duffing_case.h"

namespace lookahead {
namespace {

// RunClosedLoopCase hands spec.predictor, spec.controller and SimulationConfigOf(spec) to the
// Predictor, the NewtonFlowController and Simulate unchanged: the run is bit for bit the one
// built by hand from the three structs, for settings away from their defaults.
TEST(RunClosedLoopCaseTest, RunsTheComposedSettingsAsTheyAre) {
  ClosedLoopCase c = test::DuffingTrackingCase();
  c.predictor.horizon = 0.4;
  c.predictor.lookahead.name = "rk4";
  c.predictor.lookahead.step_count = 20;
  c.controller.gain = GainSchedule::Ramp(2.0, 6.0, 1.0);
  c.controller.preview = ControllerConfig::ReferencePreview::kCurrent;
  c.simulation.loop.name = "rk4";
  c.simulation.loop.step_size = 0.005;
  c.simulation.output_step = 0.02;
  const ClosedLoopCaseRun run = RunClosedLoopCase(c);
  Predictor predictor(*c.plant, c.predictor);
  NewtonFlowController controller(predictor, *c.reference, c.controller);
  const SimulationResult by_hand =
      Simulate(*c.plant, controller, *c.reference, Vector::Zero(2), Vector::Zero(1),
               SimulationConfigOf(c));
  EXPECT_EQ(run.result.states, by_hand.states);
  EXPECT_EQ(run.result.inputs, by_hand.inputs);
  EXPECT_FALSE(run.metrics.diverged);
}

// A field the case did not copy before it composed SimulationConfig: divergence_bound stops
// the run where |z|_inf passes it (the Duffing output settles at 0.3).
TEST(RunClosedLoopCaseTest, TheDivergenceBoundIsHonoured) {
  ClosedLoopCase c = test::DuffingTrackingCase();
  EXPECT_FALSE(RunClosedLoopCase(c).metrics.diverged);
  EXPECT_FALSE(ClosedLoopCaseToJson(RunClosedLoopCase(c))["params"].contains("divergence_bound"));
  c.simulation.divergence_bound = 0.1;
  const ClosedLoopCaseRun run = RunClosedLoopCase(c);
  EXPECT_TRUE(run.metrics.diverged);
  EXPECT_NE(run.result.divergence_reason.find("divergence_bound = 0.1"), std::string::npos)
      << run.result.divergence_reason;
  EXPECT_EQ(ClosedLoopCaseToJson(run)["params"]["divergence_bound"], 0.1);  // as it ran
}

// An unset window is [0, t_final] whatever t_final is (a fixed default such as [0, 10] would be
// refused on this 2 s run, and would cut a longer one): the run's metrics are those of the
// explicit [0, t_final].
TEST(ErrorWindowOfTest, AnUnsetWindowIsTheWholeRun) {
  ClosedLoopCase c = test::DuffingTrackingCase();
  c.error_window.reset();
  EXPECT_EQ(ErrorWindowOf(c), (std::array<double, 2>{0.0, 2.0}));
  c.simulation.t_final = 25.0;
  EXPECT_EQ(ErrorWindowOf(c), (std::array<double, 2>{0.0, 25.0}));
  c.simulation.t_final = 2.0;
  const ClosedLoopCaseRun unset = RunClosedLoopCase(c);
  c.error_window = {0.0, 2.0};
  const ClosedLoopCaseRun explicit_window = RunClosedLoopCase(c);
  EXPECT_EQ(unset.metrics.error_window, explicit_window.metrics.error_window);
  EXPECT_EQ(unset.metrics.error_integral, explicit_window.metrics.error_integral);
  c.error_window = {0.5, 1.5};
  EXPECT_EQ(ErrorWindowOf(c), (std::array<double, 2>{0.5, 1.5}));
  EXPECT_EQ(RunClosedLoopCase(c).metrics.error_window, (std::array<double, 2>{0.5, 1.5}));
}

}  // namespace
}  // namespace lookahead
