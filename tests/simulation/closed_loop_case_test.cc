// ValidateClosedLoopCase, which every front-end passes through (the studies, the case-file
// programs, the sweep, Python): each part refused by name, with the field and its value, on
// a plant the toolkit does not ship (the Duffing oscillator of test_utilities).

#include "lookahead/simulation/closed_loop_case.h"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>

#include "lookahead/control/constant_reference.h"
#include "lookahead/control/input_limits.h"
#include "test_utilities/duffing_case.h"
#include "test_utilities/duffing_plant.h"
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
  c.loop.name = "euler2";
  ExpectCaseRefused(c, ClosedLoopCasePart::kLoop, "name = \"euler2\"");
  c = DuffingCase();
  c.lookahead.step_count = 0;
  ExpectCaseRefused(c, ClosedLoopCasePart::kLookahead, "step_count = 0");
  c = DuffingCase();
  c.T = -1.0;
  ExpectCaseRefused(c, ClosedLoopCasePart::kPredictor, "horizon = -1");
  c = DuffingCase();
  c.output_step = 0.0;
  ExpectCaseRefused(c, ClosedLoopCasePart::kSimulation, "output_step = 0");
  c = DuffingCase();
  c.input_limits = SymmetricBox(test::V({1.0}), -1.0);
  ExpectCaseRefused(c, ClosedLoopCasePart::kController, "gamma = -1");
}

// A tolerance is read by the adaptive integrators only: on a fixed-step loop or lookahead it
// would change nothing, and is refused (the defaults are not a value given).
TEST(ValidateClosedLoopCaseTest, AToleranceOnAFixedStepSchemeIsRefused) {
  ClosedLoopCase c = DuffingCase();
  c.loop.rtol = 1e-6;
  ExpectCaseRefused(c, ClosedLoopCasePart::kLoop, "rtol = 1e-06; must be unset for the fixed-step");
  c = DuffingCase();
  c.lookahead.name = "rk4";
  c.lookahead.atol = 1e-3;
  ExpectCaseRefused(c, ClosedLoopCasePart::kLookahead, "atol = 0.001; must be unset");
  c = DuffingCase();
  c.lookahead.name = "cvodes-bdf";
  c.lookahead.step_count.reset();
  c.lookahead.rtol = 1e-6;
  c.lookahead.atol = 1e-9;
  EXPECT_NO_THROW(ValidateClosedLoopCase(c));
}

// The barrier keeps u in the box from a start inside it only: a u0 outside (given, or the
// default 0 outside a box that excludes it) is refused naming the entry and its value.
TEST(ValidateClosedLoopCaseTest, AnInitialInputOutsideTheInputLimitsIsRefused) {
  ClosedLoopCase c = DuffingCase();
  c.input_limits = SymmetricBox(test::V({2.0}));
  c.u0 = test::V({2.0});  // on the bound: inside
  EXPECT_NO_THROW(ValidateClosedLoopCase(c));
  c.u0 = test::V({2.5});
  ExpectCaseRefused(c, ClosedLoopCasePart::kController, "u0[0] = 2.5; must be inside the input "
                                                    "limits [-2, 2]");
  c.u0.resize(0);
  c.input_limits.lower = test::V({0.5});
  c.input_limits.upper = test::V({1.0});
  ExpectCaseRefused(c, ClosedLoopCasePart::kController, "u0[0] = 0 (the default u0 = 0)");
}

// Noise needs a sampled-data loop; a seed without noise selects nothing and is refused.
TEST(ValidateClosedLoopCaseTest, ANoiseSeedWithoutNoiseIsRefused) {
  ClosedLoopCase c = DuffingCase();
  c.measurement_noise.seed = 3;
  ExpectCaseRefused(c, ClosedLoopCasePart::kSimulation, "measurement_noise.seed = 3");
  c.sample_period = 0.1;
  c.output_step = 0.1;
  ExpectCaseRefused(c, ClosedLoopCasePart::kSimulation, "measurement_noise.seed = 3");
  c.measurement_noise.standard_deviation = 0.01;
  EXPECT_NO_THROW(ValidateClosedLoopCase(c));
}

// An unset window is [0, t_final] whatever t_final is (a fixed default such as [0, 10] would be
// refused on this 2 s run, and would cut a longer one): the run's metrics are those of the
// explicit [0, t_final].
TEST(ErrorWindowOfTest, AnUnsetWindowIsTheWholeRun) {
  ClosedLoopCase c = DuffingCase();
  c.error_window.reset();
  EXPECT_EQ(ErrorWindowOf(c), (std::array<double, 2>{0.0, 2.0}));
  c.t_final = 25.0;
  EXPECT_EQ(ErrorWindowOf(c), (std::array<double, 2>{0.0, 25.0}));
  c.t_final = 2.0;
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
