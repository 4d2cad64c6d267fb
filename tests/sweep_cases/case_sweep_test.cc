// A case file over a sweep grid (lookahead::sweep_cases): the controller variants' keys of
// the controller variants swept like any other key, numbers (controller.newton_damping,
// controller.input_limits.gamma, .upper) and names (controller.law = paper, feedforward), each
// point's case carrying its value and its row the metrics of that case; bad values refused by
// CheckGrid naming the field.
#include "lookahead/sweep/case_sweep.h"

#include <string>

#include <gtest/gtest.h>

#include "lookahead/cases/case_file.h"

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
  EXPECT_EQ(first.law, ControlLaw::kPaper);
  EXPECT_EQ(first.newton.damping, 1e-3);
  EXPECT_EQ(first.input_limits.gamma, 10.0);
  EXPECT_EQ(first.input_limits.upper, Vector::Constant(1, 1.5));
  EXPECT_EQ(first.input_limits.lower, Vector::Constant(1, -2.0));  // the file's
  const ClosedLoopCase last = sweep.CaseAt(grid.Point(15));
  EXPECT_EQ(last.law, ControlLaw::kFeedforward);
  EXPECT_EQ(last.newton.method, NewtonStepConfig::Method::kDamped);
  EXPECT_EQ(last.newton.damping, 0.01);
  EXPECT_EQ(last.input_limits.gamma, 40.0);
  EXPECT_EQ(last.input_limits.upper, Vector::Constant(1, 2.5));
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
  EXPECT_NE(Refusal(sweep, "controller.input_limits.gamma=0").find("gamma must be > 0"),
            std::string::npos);
  // A cut-off with the file's damped step: refused, never ignored.
  EXPECT_NE(Refusal(sweep, "controller.newton_cutoff=1e-6").find("controller.newton_cutoff"),
            std::string::npos);
  EXPECT_NE(Refusal(sweep, "controller.law=1").find("controller.law"), std::string::npos);
  EXPECT_EQ(Refusal(sweep, "controller.newton=damped"), "");
}

}  // namespace
}  // namespace lookahead
