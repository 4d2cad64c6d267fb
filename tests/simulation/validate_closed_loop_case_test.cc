// ValidateClosedLoopCase, which every front-end passes through (the studies, the case-file
// programs, the sweep, Python): each part refused by name, with the field and its value, on
// a plant the toolkit does not ship (the Duffing oscillator of test_utilities).

#include "lookahead/simulation/closed_loop_case.h"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>

#include "lookahead/control/input_limits.h"
#include "test_utilities/duffing_case.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

ClosedLoopCase DuffingCase() { return test::DuffingTrackingCase(); }

// The part and the message's fragment of ValidateClosedLoopCase's refusal of `c`.
void ExpectCaseRefused(const ClosedLoopCase& c, ClosedLoopCasePart part, const std::string& fragment) {
  try {
    ValidateClosedLoopCase(c);
    ADD_FAILURE() << "accepted; expected a refusal naming " << fragment;
  } catch (const InvalidClosedLoopCase& error) {
    EXPECT_EQ(error.part(), part) << error.what();
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    EXPECT_EQ(std::string(error.what()).rfind(ClosedLoopCasePartName(part) + ": ", 0), 0u)
        << error.what();
  }
}

TEST(ValidateClosedLoopCaseTest, AGoodCaseIsAccepted) {
  EXPECT_NO_THROW(ValidateClosedLoopCase(DuffingCase()));
}

TEST(ValidateClosedLoopCaseTest, EachPartIsRefusedByNameWithItsValue) {
  ClosedLoopCase c = DuffingCase();
  c.error_window = {0.0, 3.0};
  ExpectCaseRefused(c, ClosedLoopCasePart::kCase, "error_window = [0, 3]");
  c = DuffingCase();
  c.simulation.loop.name = "euler2";
  ExpectCaseRefused(c, ClosedLoopCasePart::kLoop, "name = \"euler2\"");
  c = DuffingCase();
  c.predictor.lookahead.step_count = 0;
  ExpectCaseRefused(c, ClosedLoopCasePart::kLookahead, "step_count = 0");
  c = DuffingCase();
  c.predictor.horizon = -1.0;
  ExpectCaseRefused(c, ClosedLoopCasePart::kPredictor, "horizon = -1");
  c = DuffingCase();
  c.simulation.output_step = 0.0;
  ExpectCaseRefused(c, ClosedLoopCasePart::kSimulation, "output_step = 0");
  c = DuffingCase();
  c.controller.input_limits = SymmetricBox(test::V({1.0}), -1.0);
  ExpectCaseRefused(c, ClosedLoopCasePart::kController, "gamma = -1");
}

// A tolerance is read by the adaptive integrators only: on a fixed-step loop or lookahead it
// would change nothing, and is refused (the defaults are not a value given).
TEST(ValidateClosedLoopCaseTest, AToleranceOnAFixedStepSchemeIsRefused) {
  ClosedLoopCase c = DuffingCase();
  c.simulation.loop.rtol = 1e-6;
  ExpectCaseRefused(c, ClosedLoopCasePart::kLoop, "rtol = 1e-06; must be unset for the fixed-step");
  c = DuffingCase();
  c.predictor.lookahead.name = "rk4";
  c.predictor.lookahead.atol = 1e-3;
  ExpectCaseRefused(c, ClosedLoopCasePart::kLookahead, "atol = 0.001; must be unset");
  c = DuffingCase();
  c.predictor.lookahead.name = "cvodes-bdf";
  c.predictor.lookahead.step_count.reset();
  c.predictor.lookahead.rtol = 1e-6;
  c.predictor.lookahead.atol = 1e-9;
  EXPECT_NO_THROW(ValidateClosedLoopCase(c));
}

// The barrier keeps u in the box from a start inside it only: a u0 outside (given, or the
// default 0 outside a box that excludes it) is refused naming the entry and its value.
TEST(ValidateClosedLoopCaseTest, AnInitialInputOutsideTheInputLimitsIsRefused) {
  ClosedLoopCase c = DuffingCase();
  c.controller.input_limits = SymmetricBox(test::V({2.0}));
  c.u0 = test::V({2.0});  // on the bound: inside
  EXPECT_NO_THROW(ValidateClosedLoopCase(c));
  c.u0 = test::V({2.5});
  ExpectCaseRefused(c, ClosedLoopCasePart::kController, "u0[0] = 2.5; must be inside the input "
                                                    "limits [-2, 2]");
  c.u0.resize(0);
  c.controller.input_limits.lower = test::V({0.5});
  c.controller.input_limits.upper = test::V({1.0});
  ExpectCaseRefused(c, ClosedLoopCasePart::kController, "u0[0] = 0 (the default u0 = 0)");
}

// Noise needs a sampled-data loop; a seed without noise selects nothing and is refused.
TEST(ValidateClosedLoopCaseTest, ANoiseSeedWithoutNoiseIsRefused) {
  ClosedLoopCase c = DuffingCase();
  c.simulation.measurement_noise.seed = 3;
  ExpectCaseRefused(c, ClosedLoopCasePart::kSimulation, "measurement_noise.seed = 3");
  c.simulation.sample_period = 0.1;
  c.simulation.output_step = 0.1;
  ExpectCaseRefused(c, ClosedLoopCasePart::kSimulation, "measurement_noise.seed = 3");
  c.simulation.measurement_noise.standard_deviation = 0.01;
  EXPECT_NO_THROW(ValidateClosedLoopCase(c));
}

// The case composes the library's settings structs; the two SimulationConfig fields a case
// does not take as given are refused by name, not replaced.
TEST(ValidateClosedLoopCaseTest, AStartOtherThanZeroAndAGivenMismatchFlagAreRefused) {
  ClosedLoopCase c = DuffingCase();
  c.simulation.t_initial = 0.5;
  ExpectCaseRefused(c, ClosedLoopCasePart::kSimulation, "simulation.t_initial = 0.5");
  c = DuffingCase();
  c.simulation.allow_model_mismatch = true;
  ExpectCaseRefused(c, ClosedLoopCasePart::kSimulation, "simulation.allow_model_mismatch = true");
  c = DuffingCase();
  c.controller.min_reciprocal_condition = -1.0;
  ExpectCaseRefused(c, ClosedLoopCasePart::kController, "min_reciprocal_condition = -1");
}

}  // namespace
}  // namespace lookahead
