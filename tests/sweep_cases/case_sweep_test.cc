// A case file over a sweep grid (lookahead::sweep_cases): the controller variants' keys of
// the controller variants swept like any other key, numbers (controller.newton_damping,
// controller.input_limits.gamma, .upper) and names (controller.law = paper, feedforward), each
// point's case carrying its value and its row the metrics of that case; bad values refused by
// CheckGrid naming the field.
#include "lookahead/sweep/case_sweep.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/cases/case_file.h"
#include "lookahead/core/interruption.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/simulation/metrics.h"
#include "lookahead/sweep/sweep_runner.h"

namespace lookahead {
namespace {

const std::string kExample =
    std::string(LOOKAHEAD_CASES_DIR) + "/pendulum_feedforward_limits.toml";

SweepGrid Grid(const std::vector<std::string>& specs) {
  std::vector<SweepAxis> axes;
  for (const std::string& spec : specs) axes.push_back(ParseSweepAxis(spec));
  return SweepGrid(std::move(axes), SweepCombination::kProduct);
}

// The message of CheckGrid's refusal, "" when it accepts the grid.
std::string Refusal(const CaseSweep& sweep, const std::string& spec) {
  try {
    sweep.CheckGrid(Grid({spec}));
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(CaseSweepTest, ControllerVariantKeysAreSwept) {
  const CaseSweep sweep(LoadCaseFile(kExample), CaseSweepWhat::kMetrics);
  const SweepGrid grid = Grid({"controller.law=paper,feedforward",
                               "controller.newton_damping=1e-3,0.01",
                               "controller.input_limits.gamma=10,40",
                               "controller.input_limits.upper=1.5,2.5"});
  sweep.CheckGrid(grid);
  ASSERT_EQ(grid.size(), 16u);
  const ClosedLoopCase first = sweep.CaseAt(grid.Point(0));
  EXPECT_EQ(first.controller.law, ControlLaw::kPaper);
  EXPECT_EQ(first.controller.newton.damping, 1e-3);
  EXPECT_EQ(first.controller.input_limits.gamma, 10.0);
  EXPECT_EQ(first.controller.input_limits.upper, Vector::Constant(1, 1.5));
  EXPECT_EQ(first.controller.input_limits.lower, Vector::Constant(1, -2.0));  // the file's
  const ClosedLoopCase last = sweep.CaseAt(grid.Point(15));
  EXPECT_EQ(last.controller.law, ControlLaw::kFeedforward);
  EXPECT_EQ(last.controller.newton.method, NewtonStepConfig::Method::kDamped);
  EXPECT_EQ(last.controller.newton.damping, 0.01);
  EXPECT_EQ(last.controller.input_limits.gamma, 40.0);
  EXPECT_EQ(last.controller.input_limits.upper, Vector::Constant(1, 2.5));
}

TEST(CaseSweepTest, ARowIsTheRunOfItsPointsCase) {
  const CaseSweep sweep(LoadCaseFile(kExample), CaseSweepWhat::kMetrics);
  const SweepGrid grid = Grid({"controller.law=paper,feedforward"});
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const SweepPoint point = grid.Point(i);
    const SweepRow row = sweep.Evaluate(point);
    ASSERT_EQ(row.status, kSweepOk) << row.reason;
    const ClosedLoopCaseRun run = RunClosedLoopCase(sweep.CaseAt(point));
    EXPECT_EQ(row.values.at(0), run.metrics.error_integral);   // columns(): error_integral,
    EXPECT_EQ(row.values.at(4), run.metrics.peak_abs_input);  // ..., peak_abs_input
    EXPECT_LE(run.metrics.peak_abs_input, 2.0 + 1e-15);       // the file's box |u| <= 2
  }
  EXPECT_EQ(sweep.columns().at(0), "error_integral");
  EXPECT_EQ(sweep.columns().at(4), "peak_abs_input");
  EXPECT_NE(sweep.Evaluate(grid.Point(0)).values.at(0), sweep.Evaluate(grid.Point(1)).values.at(0));
}

TEST(CaseSweepTest, BadControllerVariantValuesAreRefusedByField) {
  const CaseSweep sweep(LoadCaseFile(kExample), CaseSweepWhat::kMetrics);
  EXPECT_NE(Refusal(sweep, "controller.law=paper,enhanced").find("controller.law"),
            std::string::npos);
  EXPECT_NE(Refusal(sweep, "controller.newton_damping=0.01,-1").find("controller.newton_damping"),
            std::string::npos);
  EXPECT_NE(Refusal(sweep, "controller.input_limits.gamma=0")
                .find("controller.input_limits.gamma = 0: must be a number > 0"),
            std::string::npos);
  // A cut-off with the file's damped step: refused, never ignored.
  EXPECT_NE(Refusal(sweep, "controller.newton_cutoff=1e-6").find("controller.newton_cutoff"),
            std::string::npos);
  EXPECT_NE(Refusal(sweep, "controller.law=1").find("controller.law"), std::string::npos);
  EXPECT_EQ(Refusal(sweep, "controller.newton=damped"), "");
}

const std::string kSinusoid =
    std::string(LOOKAHEAD_CASES_DIR) + "/pendulum_sine_T0.15_preview_ahead.toml";

// boundary's analysis needs a constant target: a sinusoid case is refused when the sweep is
// made, with boundary's own reason, not as a failed row at every point.
TEST(CaseSweepTest, ABoundarySweepOfAVaryingTargetIsRefusedUpFront) {
  try {
    const CaseSweep sweep(LoadCaseFile(kSinusoid), CaseSweepWhat::kBoundary);
    ADD_FAILURE() << "a boundary sweep of a sinusoid target was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("reference: the equilibrium analysis needs a "
                                             "constant target"),
              std::string::npos)
        << error.what();
  }
  EXPECT_NO_THROW(CaseSweep(LoadCaseFile(kSinusoid), CaseSweepWhat::kMetrics));
}

// A point whose loop diverges (T = 0.01: at t = 16.2 s, inside the window [5, 35]): its row
// is "diverged" with the error integral over the window up to the divergence (finite, and
// equal to the library's ComputeMetricsUpToDivergence of the point's run), not +inf.
TEST(CaseSweepTest, ADivergedRowHasTheMetricsUpToTheDivergence) {
  const CaseSweep sweep(LoadCaseFile(kSinusoid), CaseSweepWhat::kMetrics);
  const SweepGrid grid = Grid({"controller.T=0.01"});
  const SweepRow row = sweep.Evaluate(grid.Point(0));
  ASSERT_EQ(row.status, kSweepDiverged) << row.reason;
  const ClosedLoopCaseRun run = RunClosedLoopCase(sweep.CaseAt(grid.Point(0)));
  ASSERT_TRUE(run.metrics.diverged);
  EXPECT_TRUE(std::isinf(run.metrics.error_integral));
  const TrackingMetrics up_to = ComputeMetricsUpToDivergence(run.result, ErrorWindowOf(run.spec));
  EXPECT_TRUE(std::isfinite(row.values.at(0))) << row.values.at(0);
  EXPECT_EQ(row.values.at(0), up_to.error_integral);
  EXPECT_EQ(row.values.at(1), up_to.mean_abs_error);
}

// The sinusoid's case file with its loop made CVODES allowed one internal step per call
// (CV_TOO_MUCH_WORK at the first sample, a failed solve).
CaseFile SinusoidWithAFailingSolve() {
  std::ifstream in(kSinusoid);
  std::stringstream read;
  read << in.rdbuf();
  std::string text = read.str();
  const std::string loop = "name = \"euler\"\nstep_size = 0.01";
  const std::size_t at = text.find(loop, text.find("[loop]"));
  if (at == std::string::npos) ADD_FAILURE() << "no euler loop in " << kSinusoid;
  else text.replace(at, loop.size(), "name = \"cvodes-bdf\"\nmax_steps = 1");
  return ParseCaseText(text, kSinusoid + " with a CVODES loop of max_steps = 1");
}

// A sweep tells an unstable loop from a failed solve by the row's status, not its text.
TEST(CaseSweepTest, AFailedSolveAndAnUnstableLoopGiveDifferentStatuses) {
  const CaseSweep failing(SinusoidWithAFailingSolve(), CaseSweepWhat::kMetrics);
  const SweepRow failed = failing.Evaluate(Grid({"controller.T=0.15"}).Point(0));
  EXPECT_EQ(failed.status, kSweepSolverFailure) << failed.reason;
  EXPECT_NE(failed.reason.find("CV_TOO_MUCH_WORK"), std::string::npos) << failed.reason;
  const CaseSweep paper(LoadCaseFile(kSinusoid), CaseSweepWhat::kMetrics);
  const SweepRow diverged = paper.Evaluate(Grid({"controller.T=0.01"}).Point(0));
  EXPECT_EQ(diverged.status, kSweepDiverged) << diverged.reason;
}

// An evaluation the interruption check stops is an "interrupted" row, not a "failed" one.
TEST(CaseSweepTest, AnInterruptedPointIsAnInterruptedRow) {
  const CaseSweep sweep(LoadCaseFile(kSinusoid), CaseSweepWhat::kMetrics);
  const SweepGrid grid = Grid({"controller.T=0.15"});
  const ScopedInterruptionCheck stop([] { return true; }, std::chrono::nanoseconds(0));
  const SweepRow row = EvaluateSweepPoint([&](const SweepPoint& p) { return sweep.Evaluate(p); },
                                          grid.Point(0), sweep.columns().size());
  EXPECT_EQ(row.status, kSweepInterrupted) << row.reason;
  EXPECT_NE(row.reason.find("interrupted"), std::string::npos) << row.reason;
  EXPECT_EQ(DecodeSweepRow(EncodeSweepRow(row), row.values.size()).status, kSweepInterrupted);
}

// A grid value gets the schema's text, as a file's or a flag's value does.
TEST(CaseSweepTest, AGridValueOutOfRangeGetsTheSchemasText) {
  const CaseSweep sweep(LoadCaseFile(kSinusoid), CaseSweepWhat::kMetrics);
  EXPECT_EQ(Refusal(sweep, "controller.alpha=2,-1"),
            "Invalid grid point controller.alpha=-1: controller.alpha = -1: must be a number > 0");
  EXPECT_EQ(Refusal(sweep, "lookahead.step_count=0"),
            "Invalid grid point lookahead.step_count=0: lookahead.step_count = 0: must be an "
            "integer >= 1 and <= 1000000");
  EXPECT_EQ(Refusal(sweep, "loop.integrator=rk5"),
            "Invalid grid point loop.integrator=rk5: loop.name = \"rk5\": must be one of " +
                [] {
                  std::string names;
                  for (const std::string& n : IntegratorNames()) names += (names.empty() ? "" : ", ") + n;
                  return names;
                }());
  // A point's integrator name replaces the file's settings of the old scheme (its
  // step_count under an adaptive lookahead), as a flag's does: no refusal, the step goes.
  EXPECT_EQ(Refusal(sweep, "lookahead.name=euler,cvodes-bdf"), "");
}

// The sinusoid's case file made sampled-data (noise and delay need a sample period).
CaseFile SampledSinusoid() {
  std::ifstream in(kSinusoid);
  std::stringstream read;
  read << in.rdbuf();
  std::string text = read.str();
  const std::size_t at = text.find("[simulation]");
  if (at == std::string::npos) ADD_FAILURE() << "no [simulation] in " << kSinusoid;
  else text.insert(at + std::string("[simulation]").size(), "\nsample_period = 0.01");
  return ParseCaseText(text, kSinusoid + " sampled");
}

// noise.* and delay.* are the schema's entries: applied to the point's case, refused by its
// ranges and by its rule that a setting the case would not read is refused.
TEST(CaseSweepTest, NoiseAndDelayAreTheSchemasSettings) {
  const CaseSweep sampled(SampledSinusoid(), CaseSweepWhat::kMetrics);
  const SweepGrid grid =
      Grid({"noise.standard_deviation=0.01,0.02", "noise.seed=7", "delay.samples=2"});
  sampled.CheckGrid(grid);
  const ClosedLoopCase last = sampled.CaseAt(grid.Point(1));
  EXPECT_EQ(last.simulation.measurement_noise.standard_deviation, 0.02);
  EXPECT_EQ(last.simulation.measurement_noise.seed, 7u);
  EXPECT_EQ(last.simulation.input_delay_samples, 2);
  EXPECT_EQ(Refusal(sampled, "noise.standard_deviation=-1"),
            "Invalid grid point noise.standard_deviation=-1: noise_standard_deviation = -1: must "
            "be a number >= 0");
  EXPECT_NE(Refusal(sampled, "delay.samples=1.5").find("must be an integer >= 0"),
            std::string::npos);
  EXPECT_NE(Refusal(sampled, "noise.bogus=1").find("unknown setting (noise.standard_deviation, "
                                                  "noise.seed, delay.samples)"),
            std::string::npos);
  // Without a sample period the case reads no noise: refused, never ignored.
  const CaseSweep continuous(LoadCaseFile(kSinusoid), CaseSweepWhat::kMetrics);
  EXPECT_NE(Refusal(continuous, "noise.standard_deviation=0.01")
                .find("not read by this case: it is read when simulation.sample_period is set"),
            std::string::npos)
      << Refusal(continuous, "noise.standard_deviation=0.01");
}

// The overrides (sweep's flags, --law feedforward among them) apply to every point; a grid
// field that sets what a flag sets is refused.
TEST(CaseSweepTest, TheOverridesApplyToEveryPoint) {
  CaseOverrides feedforward;
  feedforward.Set("law", SettingValue::Text("feedforward"), "--law");
  const CaseSweep with_law(LoadCaseFile(kSinusoid), CaseSweepWhat::kMetrics, feedforward);
  const CaseSweep paper(LoadCaseFile(kSinusoid), CaseSweepWhat::kMetrics);
  const SweepGrid grid = Grid({"controller.alpha=10,20"});
  with_law.CheckGrid(grid);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_EQ(with_law.CaseAt(grid.Point(i)).controller.law, ControlLaw::kFeedforward);
    EXPECT_EQ(paper.CaseAt(grid.Point(i)).controller.law, ControlLaw::kPaper);
    EXPECT_EQ(with_law.CaseAt(grid.Point(i)).controller.gain.final_alpha(), i == 0 ? 10.0 : 20.0);
    const SweepRow a = with_law.Evaluate(grid.Point(i));
    const SweepRow b = paper.Evaluate(grid.Point(i));
    ASSERT_EQ(a.status, kSweepOk) << a.reason;
    EXPECT_NE(a.values.at(0), b.values.at(0));  // the feed-forward law's error integral
  }
  CaseOverrides alpha;
  alpha.Set("alpha", SettingValue::Number(5.0), "--alpha");
  const CaseSweep with_alpha(LoadCaseFile(kSinusoid), CaseSweepWhat::kMetrics, alpha);
  EXPECT_EQ(Refusal(with_alpha, "controller.alpha=1,2"),
            "Invalid command line: --alpha and --grid controller.alpha set the same setting; "
            "give one");
  EXPECT_NE(Refusal(with_alpha, "controller.alpha_schedule.final=1,2").find("--alpha and --grid"),
            std::string::npos);
  EXPECT_EQ(Refusal(with_alpha, "controller.T=0.1,0.2"), "");
}

}  // namespace
}  // namespace lookahead
