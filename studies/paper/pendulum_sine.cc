// Paper Fig. 5: the inverted pendulum tracking r(t) = pi/6 + (pi/8) sin t (Sec. III.B), every
// case with both reference previews: r(t + T) (Eq. 15 as the paper writes it) and r(t).
//
// Plant x1' = x2, x2' = a sin x1 - b x2 + u, a = 1, b = 0.2, y = x1, x0 = 0, u0 = 0, run to
// t = 35 s. Cases: T = 2 (paper: stable, no tracking); T = 0.15 (paper: unstable, |x1| about
// 1e21 at t = 35); T = 0.15 with alpha = 20 and T = 0.2 with alpha = 8 (paper: tracking, with
// E = int_5^35 |r - x1| dt = 1.056 and 1.419). error_integral is that E (window [5, 35]).
// Run:    pendulum_sine [--out DIR] [--quick] [--preview t+T|t] [shared flags, see --help]
// Writes: DIR/summary.json, DIR/<case>.csv, DIR/pendulum_sine.{png,svg} (three panels: the
//         tracking cases and r with preview t+T, the same with preview t, and |x1| of the
//         unstable T = 0.15 case on a log axis), DIR/pendulum_sine_error.{png,svg}
//         (|r - x1| on a log axis, every case, clipped at 10); a table on stdout.
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "common/closed_loop_case.h"
#include "common/closed_loop_study.h"
#include "common/study_options.h"
#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/systems/inverted_pendulum_plant.h"

namespace {

using namespace lookahead;
using Preview = ControllerConfig::ReferencePreview;

constexpr double kFullRun = 35.0;     // s, the paper's
constexpr double kQuickRun = 10.0;    // s
constexpr double kWindowStart = 5.0;  // s, the paper's E starts at t = 5

struct PaperCase {
  double T;
  double alpha;
};
constexpr PaperCase kCases[] = {{2.0, 1.0}, {0.15, 1.0}, {0.15, 20.0}, {0.2, 8.0}};

bool IsUnstablePaperCase(const ClosedLoopCase& c) {
  return c.predictor.horizon == 0.15 && c.controller.gain.final_alpha() == 1.0;
}

// The previews this run takes: both, or the one --preview names.
std::vector<Preview> Previews(const StudyOptions& options) {
  if (options.Has("preview")) return {ParseReferencePreview(*options.Text("preview"))};
  return {Preview::kAhead, Preview::kCurrent};
}

// The cases this run takes: the paper's per preview, with the shared flags applied.
std::vector<ClosedLoopCase> Cases(const StudyOptions& options) {
  const double t_final = options.quick ? kQuickRun : kFullRun;
  auto plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  auto target = std::make_shared<const SinusoidReference>(
      Vector::Constant(1, std::numbers::pi / 6), Vector::Constant(1, std::numbers::pi / 8), 1.0);

  std::vector<ClosedLoopCase> cases;
  for (Preview preview : Previews(options)) {
    std::vector<ClosedLoopCase> paper;
    for (const PaperCase& pc : kCases) {
      ClosedLoopCase c;
      c.label = CaseLabel(pc.T, pc.alpha);
      c.plant = plant;
      c.reference = target;
      c.predictor.horizon = pc.T;
      c.controller.gain = GainSchedule(pc.alpha);
      c.controller.preview = preview;
      c.simulation.t_final = t_final;
      c.error_window = {kWindowStart, t_final};
      paper.push_back(c);
    }
    for (ClosedLoopCase c : ResolveCases(paper, options)) {
      c.label += ", preview " + ReferencePreviewName(preview);
      cases.push_back(c);
    }
  }
  return cases;
}

// Usage errors (a flag that no case can take) are found here, before anything is written.
void Validate(const StudyOptions& options) { ValidateStudyCases(Cases(options), options); }

int Run(const StudyOptions& options) {
  const std::vector<Preview> previews = Previews(options);
  const std::vector<ClosedLoopCaseRun> runs = RunCases(options.study, Cases(options));

  JsonSummary summary(options.study, options.command_line);
  summary.root()["options"] = options.ToJson();
  for (const ClosedLoopCaseRun& run : runs) summary.AddCase(ClosedLoopCaseToJson(run));
  PrintClosedLoopTable(options.study, runs);

  const std::vector<std::string> csv = WriteCaseCsvFiles(runs, options.out);
  MultiPanelFigure figure;
  figure.title = "Fig. 5: inverted pendulum (a = 1, b = 0.2), target r(t) = pi/6 + (pi/8) sin t";
  Figure unstable;
  unstable.title = "unstable T = 0.15, alpha = 1";
  unstable.x_label = "time t (s)";
  unstable.y_label = "|x1(t)| (rad, log scale)";
  unstable.log_y = true;
  unstable.legend = LegendPosition::kBelow;
  for (Preview preview : previews) {
    Figure panel;
    panel.title = "tracking cases, preview r(" + ReferencePreviewName(preview) + ")";
    panel.x_label = "time t (s)";
    panel.y_label = "angle x1(t) (rad)";
    panel.legend = LegendPosition::kBelow;
    bool reference_drawn = false;
    for (const ClosedLoopCaseRun& run : runs) {
      if (run.spec.controller.preview != preview) continue;
      if (IsUnstablePaperCase(run.spec)) {
        unstable.series.push_back(AbsoluteOutputSeries(run, run.spec.label));
        continue;
      }
      if (!reference_drawn) {
        Series reference = ReferenceSeries(run, "target r(t)");
        reference.style = "dashdot";
        reference.color = "#000000";
        reference.line_width = 1.5;
        panel.series.push_back(reference);
        reference_drawn = true;
      }
      panel.series.push_back(OutputSeries(run, run.spec.label));
    }
    if (!panel.series.empty()) figure.panels.push_back(panel);
  }
  if (!unstable.series.empty()) figure.panels.push_back(unstable);
  RenderOptions wide;
  wide.width = 1800;
  wide.height = 700;
  RenderFigure(figure, options.out / "pendulum_sine", wide);
  // The unstable T = 0.15 cases reach 1e21; clipped here (they are in Fig. 5's third panel)
  // so that the tracking cases' errors stay readable.
  Figure error = TrackingErrorFigure(
      "Inverted pendulum, sinusoidal target: tracking error (unstable cases clipped at 10)", runs);
  error.y_range = AxisRange{1e-6, 10.0};
  RenderFigure(error, options.out / "pendulum_sine_error", WideFigureOptions());
  summary.root()["outputs"] = OutputFilesJson({"pendulum_sine", "pendulum_sine_error"}, csv);
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return RunStudy(argc, argv,
                  {"pendulum_sine",
                   "Paper Fig. 5: inverted pendulum tracking pi/6 + (pi/8) sin t with T = 2; "
                   "T = 0.15; T = 0.15, alpha = 20; T = 0.2, alpha = 8; each with the preview "
                   "r(t+T) and r(t); E = int_5^35 |r - x1| dt.",
                   nullptr, Validate, StudySettingGroupsWithControllerVariants()},
                  Run);
}
