// The controller variants of a case file run as the library runs them: the paper's
// pendulum-sine case with law = "feedforward" (and with the example file's damped Newton step
// and input limits) against the ClosedLoopCase built in C++ with the same options, metric for
// metric; the input limits respected in the run, on the pendulum and on an expression plant
// the toolkit does not ship (the two tanks of data/cases/two_tanks.toml).
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/cases/case_file.h"
#include "lookahead/control/input_limits.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/systems/inverted_pendulum_plant.h"

namespace lookahead {
namespace {

const std::string kCases = LOOKAHEAD_CASES_DIR;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_FALSE(text.str().empty()) << path;
  return text.str();
}

// The text with `after` followed by `added` (the first occurrence of `after`).
std::string Insert(std::string text, const std::string& after, const std::string& added) {
  const std::size_t at = text.find(after);
  EXPECT_NE(at, std::string::npos) << after;
  if (at != std::string::npos) text.insert(at + after.size(), added);
  return text;
}

// Paper Fig. 5's case in C++: pendulum a = 1, b = 0.2, r = pi/6 + (pi/8) sin t, T = 0.15,
// alpha = 20, preview t+T, Euler loop dt = 0.01, Euler lookahead 100 steps, E over [5, 35].
ClosedLoopCase PaperPendulumSine() {
  ClosedLoopCase c;
  c.label = "library";
  c.plant = std::make_shared<InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<SinusoidReference>(Vector::Constant(1, M_PI / 6.0),
                                                    Vector::Constant(1, M_PI / 8.0), 1.0);
  c.predictor.horizon = 0.15;
  c.controller.gain = GainSchedule(20.0);
  c.simulation.t_final = 35.0;
  c.error_window = {5.0, 35.0};
  return c;
}

// Every metric equal: the file and the library build the same loop, so the runs are the same
// arithmetic (no tolerance).
void ExpectSameRun(const ClosedLoopCaseRun& file, const ClosedLoopCaseRun& library) {
  const TrackingMetrics& a = file.metrics;
  const TrackingMetrics& b = library.metrics;
  EXPECT_EQ(a.error_integral, b.error_integral);
  EXPECT_EQ(a.mean_abs_error, b.mean_abs_error);
  EXPECT_EQ(a.max_abs_output, b.max_abs_output);
  EXPECT_EQ(a.peak_abs_input, b.peak_abs_input);
  EXPECT_EQ(a.peak_abs_input_rate, b.peak_abs_input_rate);
  EXPECT_EQ(a.min_reciprocal_condition, b.min_reciprocal_condition);
  EXPECT_EQ(a.diverged, b.diverged);
  ASSERT_EQ(file.result.inputs.rows(), library.result.inputs.rows());
  EXPECT_EQ(file.result.inputs, library.result.inputs);
}

TEST(CaseControllerVariantsTest, FeedforwardFromTheFileIsTheLibrarysFeedforward) {
  const std::string paper = ReadText(kCases + "/pendulum_sine_T0.15_alpha20_preview_ahead.toml");
  const std::string text = Insert(paper, "preview = \"t+T\"\n", "law = \"feedforward\"\n");
  const ClosedLoopCaseRun from_file =
      RunClosedLoopCase(ParseCaseText(text, "feedforward.toml").closed_loop);
  ClosedLoopCase library = PaperPendulumSine();
  library.controller.law = ControlLaw::kFeedforward;
  ExpectSameRun(from_file, RunClosedLoopCase(library));
  // The law did change the run: the paper's law from the same file tracks differently.
  const ClosedLoopCaseRun paper_run =
      RunClosedLoopCase(ParseCaseText(paper, "paper.toml").closed_loop);
  EXPECT_NE(paper_run.metrics.error_integral, from_file.metrics.error_integral);
  ExpectSameRun(paper_run, RunClosedLoopCase(PaperPendulumSine()));
}

TEST(CaseControllerVariantsTest, ExampleFileRunsTheLibrarysVariantsInsideItsBox) {
  const CaseFile file = LoadCaseFile(kCases + "/pendulum_feedforward_limits.toml");
  const ClosedLoopCaseRun from_file = RunClosedLoopCase(file.closed_loop);
  ClosedLoopCase library = PaperPendulumSine();
  library.controller.law = ControlLaw::kFeedforward;
  library.controller.newton.method = NewtonStepConfig::Method::kDamped;
  library.controller.newton.damping = 1e-3;
  library.controller.input_limits = SymmetricBox(Vector::Constant(1, 2.0), 20.0);
  const ClosedLoopCaseRun library_run = RunClosedLoopCase(library);
  ExpectSameRun(from_file, library_run);
  EXPECT_FALSE(from_file.metrics.diverged);
  // Forward Euler with gamma dt = 0.2 <= 1 never leaves the box; 2 ulp of the bound for the
  // rounding of u + dt u' (as the library's own barrier test).
  const double slack = 2.0 * 2.0 * std::numeric_limits<double>::epsilon();
  EXPECT_LE(from_file.metrics.peak_abs_input, 2.0 + slack);
  EXPECT_LE(MaxLimitViolation(file.closed_loop.controller.input_limits, from_file.result.states,
                              from_file.result.inputs),
            slack);
  // The box is active: without it the same law goes beyond 2.
  ClosedLoopCase unlimited = library;
  unlimited.controller.input_limits = InputLimits{};
  EXPECT_GT(RunClosedLoopCase(unlimited).metrics.peak_abs_input, 2.0 + 0.1);
}

#ifdef LOOKAHEAD_TEST_WITH_EXPRESSIONS
TEST(CaseControllerVariantsTest, ExpressionPlantKeepsItsInputInTheBox) {
  // The two tanks from u0 = 0.3 fill tank 1 with a pump rate well above the equilibrium's
  // u* = c2 sqrt(r) = 0.4; the box [0.1, 0.6] holds it below that peak.
  const std::string own = ReadText(kCases + "/two_tanks.toml");
  const ClosedLoopCaseRun free_run =
      RunClosedLoopCase(ParseCaseText(own, "two_tanks.toml").closed_loop);
  ASSERT_GT(free_run.metrics.peak_abs_input, 0.6 + 0.05) << "the box would not be active";
  const std::string limited_text =
      Insert(own, "derivative_method = \"integrator\"\n",
             "[controller.input_limits]\nlower = 0.1\nupper = [0.6]\ngamma = 50\n");
  const CaseFile limited = ParseCaseText(limited_text, "two_tanks_limited.toml");
  const ClosedLoopCaseRun run = RunClosedLoopCase(limited.closed_loop);
  EXPECT_FALSE(run.metrics.diverged);
  const Matrix& u = run.result.inputs;
  ASSERT_GT(u.rows(), 1000);
  // gamma dt = 0.5 <= 1 with the Euler loop: inside the box up to the rounding of u + dt u'.
  const double slack = 2.0 * 0.6 * std::numeric_limits<double>::epsilon();
  EXPECT_GE(u.minCoeff(), 0.1 - slack);
  EXPECT_LE(u.maxCoeff(), 0.6 + slack);
  EXPECT_LE(MaxLimitViolation(limited.closed_loop.controller.input_limits, run.result.states, u),
            slack);
  // The barrier was working: the input reached the upper bound's neighbourhood, and the level
  // still converges to the target (u* = 0.4 is inside the box).
  EXPECT_GT(u.maxCoeff(), 0.6 - 0.01);
  const Eigen::Index last = run.result.outputs.rows() - 1;
  EXPECT_NEAR(run.result.outputs(last, 0), 1.0, 1e-3);
}
#endif

}  // namespace
}  // namespace lookahead
