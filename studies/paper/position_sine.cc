// Paper Fig. 3: the unstable position plant (a = 0.5) tracking r(t) = 2 + sin t (Sec. III.A),
// plus the start-up jerk remedy the paper leaves for future work.
//
// Plant y' = v, v' = a v + u with a = 0.5 (untransformed, y = position), x0 = 0, u0 = 0.
// Cases: T = 3 (stable by Prop. 2, T > 1 / (alpha - a) = 2, but lags the target); T = 0.4 with
// alpha = 5 (stable, T > 1/4.5, and tracks; large jerk in the first seconds); and T = 0.4 with
// alpha ramped linearly from 1 to 5 over the first 3 s (GainSchedule::Ramp), whose effect on
// the peak |u'| and on the tracking error the summary records. Besides the shared metrics
// (error_integral over the whole run) each case has error_integral_after_startup over [3, end].
// Run:    position_sine [--out DIR] [--quick] [shared flags, see --help]
// Writes: DIR/summary.json, DIR/<case>.csv, DIR/position_sine.{png,svg} (y and r, Fig. 3),
//         DIR/position_sine_input_rate.{png,svg} (u'(t): the jerk), DIR/position_sine_error
//         .{png,svg} (|r - y| on a log axis); a table on stdout.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "common/closed_loop_case.h"
#include "common/closed_loop_study.h"
#include "common/study_options.h"
#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/simulation/metrics.h"
#include "lookahead/systems/lti_plant.h"

namespace {

using namespace lookahead;

constexpr double kDrag = 0.5;        // a > 0: the plant is unstable
constexpr double kFullRun = 20.0;    // s: about three periods of the target
constexpr double kQuickRun = 6.0;    // s
constexpr double kStartUp = 3.0;     // s: the paper's "first 3 seconds", also the ramp time

// The cases this run takes: the paper's, with the shared flags applied.
std::vector<ClosedLoopCase> Cases(const StudyOptions& options) {
  const double t_final = options.quick ? kQuickRun : kFullRun;
  auto plant = std::make_shared<const LtiPlant>(MakePositionWithDrag(kDrag, 0.0));
  auto target = std::make_shared<const SinusoidReference>(Vector::Constant(1, 2.0),
                                                          Vector::Constant(1, 1.0), 1.0);
  std::vector<ClosedLoopCase> paper;
  auto add = [&](double T, const GainSchedule& gain, const std::string& label) {
    ClosedLoopCase c;
    c.label = label;
    c.plant = plant;
    c.reference = target;
    c.predictor.horizon = T;
    c.controller.gain = gain;
    c.simulation.t_final = t_final;
    c.error_window = {0.0, t_final};
    paper.push_back(c);
  };
  add(3.0, GainSchedule(1.0), CaseLabel(3.0, 1.0));
  add(0.4, GainSchedule(5.0), CaseLabel(0.4, 5.0));
  const GainSchedule ramp = GainSchedule::Ramp(1.0, 5.0, kStartUp);
  add(0.4, ramp, "T = 0.4, " + ramp.Describe());
  return ResolveCases(paper, options);
}

// Usage errors (a flag that no case can take) are found here, before anything is written.
void Validate(const StudyOptions& options) { ValidateStudyCases(Cases(options), options); }

int Run(const StudyOptions& options) {
  const double t_final = options.quick ? kQuickRun : kFullRun;
  const std::vector<ClosedLoopCaseRun> runs = RunCases(options.study, Cases(options));

  JsonSummary summary(options.study, options.command_line);
  summary.root()["options"] = options.ToJson();
  for (const ClosedLoopCaseRun& run : runs) {
    nlohmann::json json = ClosedLoopCaseToJson(run);
    const TrackingMetrics late = ComputeMetrics(run.result, {kStartUp, t_final});
    json["metrics"]["error_integral_after_startup"] =
        std::isfinite(late.error_integral) ? nlohmann::json(late.error_integral) : nlohmann::json();
    json["metrics"]["startup_window"] = {kStartUp, t_final};
    summary.AddCase(json);
  }
  PrintClosedLoopTable(options.study, runs);

  const std::vector<std::string> csv = WriteCaseCsvFiles(runs, options.out);
  Figure figure;
  figure.title = "Fig. 3: position control, unstable plant (a = 0.5), target r(t) = 2 + sin t";
  figure.x_label = "time t (s)";
  figure.y_label = "position y(t) (m)";
  Series reference = ReferenceSeries(runs.front(), "target r(t) = 2 + sin t");
  reference.style = "dashdot";
  reference.color = "#000000";
  reference.line_width = 1.5;
  figure.series.push_back(reference);
  for (const ClosedLoopCaseRun& run : runs) figure.series.push_back(OutputSeries(run, run.spec.label));
  figure.legend = LegendPosition::kBelow;
  RenderFigure(figure, options.out / "position_sine");

  Figure rate;
  rate.title = "Position control, sinusoidal target: input rate u'(t) (start-up jerk)";
  rate.x_label = "time t (s)";
  rate.y_label = "input rate u'(t) (m/s³)";
  for (const ClosedLoopCaseRun& run : runs) rate.series.push_back(InputRateSeries(run, run.spec.label));
  rate.legend = LegendPosition::kBelow;
  RenderFigure(rate, options.out / "position_sine_input_rate");
  RenderFigure(TrackingErrorFigure("Position control, sinusoidal target: tracking error", runs),
               options.out / "position_sine_error",
               WideFigureOptions());
  summary.root()["outputs"] = OutputFilesJson(
      {"position_sine", "position_sine_input_rate", "position_sine_error"}, csv);
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return RunStudy(argc, argv,
                  {"position_sine",
                   "Paper Fig. 3: unstable position plant (a = 0.5) tracking 2 + sin t: T = 3; "
                   "T = 0.4 with alpha = 5; and alpha ramped 1 -> 5 over 3 s (start-up jerk).",
                   nullptr, Validate, StudySettingGroupsWithControllerVariants()},
                  Run);
}
