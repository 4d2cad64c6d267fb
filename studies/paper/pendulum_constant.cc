// Paper Fig. 4: the inverted pendulum regulated to the constant angle pi/6 (Sec. III.B).
//
// Plant x1' = x2, x2' = a sin x1 - b x2 + u with a = 1, b = 0.2, y = x1 (angle from the upper
// equilibrium), x0 = 0, u0 = 0, target pi/6. Cases T = 2 (the paper: stable, tracks) and
// T = 0.8 (the paper: unstable, no tracking).
// Run:    pendulum_constant [--out DIR] [--quick] [shared flags, see --help]
// Writes: DIR/summary.json, DIR/<case>.csv, DIR/pendulum_constant.{png,svg} (x1(t) and the
//         target, Fig. 4), DIR/pendulum_constant_error.{png,svg} (|r - x1| on a log axis);
//         a table on stdout.
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "common/closed_loop_case.h"
#include "common/closed_loop_study.h"
#include "common/study_options.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/systems/inverted_pendulum_plant.h"

namespace {

using namespace lookahead;

constexpr double kFullRun = 40.0;  // s: T = 2 settles with a period of about 10 s
constexpr double kQuickRun = 8.0;  // s

// The cases this run takes: the paper's, with the shared flags applied.
std::vector<ClosedLoopCase> Cases(const StudyOptions& options) {
  const double t_final = options.quick ? kQuickRun : kFullRun;
  auto plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  auto target = std::make_shared<const ConstantReference>(Vector::Constant(1, std::numbers::pi / 6));
  std::vector<ClosedLoopCase> paper;
  for (double T : {2.0, 0.8}) {
    ClosedLoopCase c;
    c.label = CaseLabel(T, 1.0);
    c.plant = plant;
    c.reference = target;
    c.predictor.horizon = T;
    c.simulation.t_final = t_final;
    c.error_window = {0.0, t_final};
    paper.push_back(c);
  }
  return ResolveCases(paper, options);
}

// Usage errors (a flag that no case can take) are found here, before anything is written.
void Validate(const StudyOptions& options) { ValidateStudyCases(Cases(options), options); }

int Run(const StudyOptions& options) {
  const std::vector<ClosedLoopCaseRun> runs = RunCases(options.study, Cases(options));

  JsonSummary summary(options.study, options.command_line);
  summary.root()["options"] = options.ToJson();
  for (const ClosedLoopCaseRun& run : runs) summary.AddCase(ClosedLoopCaseToJson(run));
  PrintClosedLoopTable(options.study, runs);

  const std::vector<std::string> csv = WriteCaseCsvFiles(runs, options.out);
  Figure figure;
  figure.title = "Fig. 4: inverted pendulum (a = 1, b = 0.2), constant target pi/6";
  figure.x_label = "time t (s)";
  figure.y_label = "angle x1(t) (rad)";
  Series reference = ReferenceSeries(runs.front(), "target pi/6");
  reference.style = "dotted";
  reference.color = "#000000";
  reference.line_width = 1.5;
  figure.series.push_back(reference);
  for (const ClosedLoopCaseRun& run : runs) figure.series.push_back(OutputSeries(run, run.spec.label));
  figure.legend = LegendPosition::kBelow;
  RenderFigure(figure, options.out / "pendulum_constant");
  RenderFigure(TrackingErrorFigure("Inverted pendulum, constant target: tracking error", runs),
               options.out / "pendulum_constant_error",
               WideFigureOptions());
  summary.root()["outputs"] =
      OutputFilesJson({"pendulum_constant", "pendulum_constant_error"}, csv);
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return RunStudy(argc, argv,
                  {"pendulum_constant",
                   "Paper Fig. 4: inverted pendulum (a = 1, b = 0.2) regulated to pi/6 with "
                   "T = 2 and T = 0.8.",
                   nullptr, Validate, StudySettingGroupsWithControllerVariants()},
                  Run);
}
