// The controller variants of the follow-up literature against the paper's law: the
// feed-forward law, input limits kept by an integral control barrier function, on the
// pendulum-sine case of Fig. 5 and on a quadrotor flying three paths at two speeds.
//
// Cases (each with the paper law, the feed-forward law, and the feed-forward law with input
// limits kept by the barrier; the limits are ones the unconstrained laws exceed):
//   pendulum: a = 1, b = 0.2, target pi/6 + (pi/8) sin t, T = 0.15, alpha = 20, the paper's
//     Euler loop (dt = 0.01) and lookahead (100 steps), t to 35 s, E over [5, 35];
//     limits |u| <= kPendulumInputLimit;
//   quadrotor (QuadrotorPlant, 1 kg): horizontal circle, vertical circle and figure-eight of
//     radius kRadius at kSlowSpeed and kFastSpeed, controller sampled at 100 Hz (RK4 plant
//     between samples), T = 1, alpha = kQuadAlpha, RK4 lookahead of 20 steps; starts on the
//     path with the path's velocity, hovering; limits: thrust in [kThrustMin, kThrustMax],
//     roll and pitch rates |p|, |q| <= kTiltRateLimit, yaw rate |r| <= kYawRateLimit.
// Metrics per case (summary.json "variants"): RMSE of position (of the angle for the
// pendulum) over the case's window, peak |u_i| and |u_i'| per input, the largest violation of
// the limits (every case is measured against its plant's limits; zero with the barrier), and
// the cost per control step (wall time, and lookahead steps).
// Run:    variants [--out DIR] [--quick] [--newton lu|damped|pinv] [--input-limits ...]
//         [--barrier-gamma G] [shared flags, see --help]  (--law is refused: the study runs
//         both laws; --input-limits replaces the limited cases' box and the box every case is
//         measured against)
// Writes: DIR/summary.json, DIR/<case>.csv, DIR/variants_paths.{png,svg} (top and side views
//         of the fast paths against the targets), DIR/variants_inputs.{png,svg} (the
//         quadrotor's inputs on the fast figure-eight against their limits),
//         DIR/variants_pendulum.{png,svg} (pendulum error and input); a table on stdout.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "common/closed_loop_case.h"
#include "common/closed_loop_study.h"
#include "common/study_options.h"
#include "lookahead/control/input_limits.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/validation.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/simulation/quadrotor_path_case.h"
#include "lookahead/simulation/tracking_rmse.h"

namespace {

using namespace lookahead;
constexpr double kPi = std::numbers::pi;

// Pendulum: the paper's tracking case of Fig. 5.
constexpr double kPendulumT = 0.15;
constexpr double kPendulumAlpha = 20.0;
constexpr double kPendulumInputLimit = 2.0;  // the law peaks at 36 in the start-up, 1.19 after

// Quadrotor flights.
constexpr double kRadius = 2.0;       // m
constexpr double kHeight = 1.0;       // m, the paths' centre height
constexpr double kSlowSpeed = 1.0;    // m/s along the path
constexpr double kFastSpeed = 2.0;    // m/s
constexpr double kQuadT = 0.5;        // s
constexpr double kQuadAlpha = 10.0;   // > 3 / T = 6 (stability of the paper law at hover)
constexpr double kSamplePeriod = 0.01;  // s: 100 Hz
constexpr double kThrustMin = 7.5;    // N (1 kg: hover 9.81 N)
constexpr double kThrustMax = 11.2;   // N
constexpr double kTiltRateLimit = 0.8;  // rad/s, roll and pitch rate
constexpr double kYawRateLimit = 0.1;   // rad/s
constexpr double kBarrierGamma = 20.0;  // 1/s: gamma dt = 0.2 <= 1

enum class Variant { kPaper, kFeedforward, kLimited };
constexpr Variant kVariants[] = {Variant::kPaper, Variant::kFeedforward, Variant::kLimited};

std::string VariantName(Variant v) {
  switch (v) {
    case Variant::kPaper: return "paper";
    case Variant::kFeedforward: return "feedforward";
    case Variant::kLimited: return "feedforward + limits";
  }
  return "paper";
}

using Path = QuadrotorPath;
constexpr Path kPaths[] = {Path::kHorizontalCircle, Path::kVerticalCircle, Path::kFigureEight};

std::string PathName(Path p) { return QuadrotorPathName(p); }

// The limits of a plant: from --input-limits when given (one entry: every input), else the
// study's own.
InputLimits PlantLimits(const ClosedLoopCase& c, const StudyOptions& options, bool quadrotor) {
  ClosedLoopCase probe = c;
  if (const SettingValue* box = options.settings.Find("input_limits")) {
    CaseOverrides only_limits;
    only_limits.Set("input_limits", *box, "--input-limits");
    probe = ApplyCaseOverrides(probe, only_limits);
  } else if (quadrotor) {
    probe.controller.input_limits.lower =
        (Vector(4) << kThrustMin, -kTiltRateLimit, -kTiltRateLimit, -kYawRateLimit).finished();
    probe.controller.input_limits.upper = (Vector(4) << kThrustMax, kTiltRateLimit, kTiltRateLimit,
                                kYawRateLimit).finished();
  } else {
    probe.controller.input_limits = SymmetricBox(Vector::Constant(1, kPendulumInputLimit));
  }
  probe.controller.input_limits.gamma = options.Number("barrier_gamma").value_or(kBarrierGamma);
  return probe.controller.input_limits;
}

ClosedLoopCase WithVariant(ClosedLoopCase c, Variant v, const InputLimits& limits) {
  c.label += ", " + VariantName(v);
  c.controller.law = v == Variant::kPaper ? ControlLaw::kPaper : ControlLaw::kFeedforward;
  // ApplyStudyOptions gave every case the --input-limits box: only the limited variant keeps it.
  c.controller.input_limits = v == Variant::kLimited ? limits : InputLimits{};
  return c;
}

std::vector<ClosedLoopCase> PendulumCases(const StudyOptions& options) {
  ClosedLoopCase c;
  c.label = "pendulum";
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(Vector::Constant(1, kPi / 6),
                                                          Vector::Constant(1, kPi / 8), 1.0);
  c.predictor.horizon = kPendulumT;
  c.controller.gain = GainSchedule(kPendulumAlpha);
  c.simulation.t_final = options.quick ? 10.0 : 35.0;
  c.error_window = {5.0, c.simulation.t_final};
  c = ApplyStudyOptions(c, options);
  const InputLimits limits = PlantLimits(c, options, false);
  std::vector<ClosedLoopCase> cases;
  for (Variant v : kVariants) cases.push_back(WithVariant(c, v, limits));
  return cases;
}

std::vector<ClosedLoopCase> QuadrotorCases(const StudyOptions& options) {
  std::vector<ClosedLoopCase> cases;
  for (Path path : kPaths) {
    for (double speed : {kSlowSpeed, kFastSpeed}) {
      QuadrotorPathSettings settings;
      settings.path = path;
      settings.speed = speed;
      settings.radius = kRadius;
      settings.height = kHeight;
      settings.T = kQuadT;
      settings.alpha = kQuadAlpha;
      settings.sample_period = kSamplePeriod;
      settings.t_final = options.quick ? 3.0 : 10.0;
      settings.window_start = options.quick ? 1.0 : 2.0;
      ClosedLoopCase c = QuadrotorPathCase(settings);
      c = ApplyStudyOptions(c, options);
      const InputLimits limits = PlantLimits(c, options, true);
      for (Variant v : kVariants) cases.push_back(WithVariant(c, v, limits));
    }
  }
  return cases;
}

std::vector<ClosedLoopCase> Cases(const StudyOptions& options) {
  std::vector<ClosedLoopCase> cases = PendulumCases(options);
  for (ClosedLoopCase& c : QuadrotorCases(options)) cases.push_back(std::move(c));
  return cases;
}

bool IsQuadrotor(const ClosedLoopCaseRun& run) { return run.spec.plant->name() == "quadrotor"; }

// RMSE of the position (outputs 0..2, the angle for the pendulum) over the case's window.
double PositionRmse(const ClosedLoopCaseRun& run) {
  return TrackingRmse(run.result, ErrorWindowOf(run.spec), IsQuadrotor(run) ? 3 : 1);
}

// max over samples of |column| per column, NaN entries skipped.
Vector ColumnPeaks(const Matrix& values) {
  Vector peaks = Vector::Zero(values.cols());
  for (Eigen::Index j = 0; j < values.cols(); ++j) {
    for (Eigen::Index i = 0; i < values.rows(); ++i) {
      if (!std::isnan(values(i, j))) peaks(j) = std::max(peaks(j), std::abs(values(i, j)));
    }
  }
  return peaks;
}

// The variants' metrics of a run, measured against its plant's limits.
nlohmann::json VariantMetrics(const ClosedLoopCaseRun& run, const InputLimits& limits) {
  const SimulationResult& r = run.result;
  const double step = run.spec.simulation.sample_period.value_or(r.loop_step_size);
  const double steps = std::round((r.time.back() - r.time.front()) / step);
  return {{"rmse_position", PositionRmse(run)},
          {"peak_abs_input", VectorToJson(ColumnPeaks(r.inputs))},
          {"peak_abs_input_rate", VectorToJson(ColumnPeaks(r.input_rates))},
          {"limits", DescribeInputLimits(limits)},
          {"limit_violation", MaxLimitViolation(limits, r.states, r.inputs)},
          {"control_steps", steps},
          {"lookahead_steps_per_control_step", static_cast<double>(r.lookahead.steps) / steps},
          {"wall_microseconds_per_control_step", 1e6 * run.wall_seconds / steps}};
}

// "pendulum, paper" -> "pendulum"; a run's case without its variant.
std::string CaseStem(const std::string& label) { return label.substr(0, label.find(", ")); }

Series PathSeries(const Matrix& values, int x, int y, const std::string& label) {
  Series s;
  s.label = label;
  for (Eigen::Index i = 0; i < values.rows(); ++i) {
    s.x.push_back(values(i, x));
    s.y.push_back(values(i, y));
  }
  return s;
}

// Top (x, y) and side (x, z) views of the fast paths, every variant against the target.
MultiPanelFigure PathsFigure(const std::vector<ClosedLoopCaseRun>& runs) {
  MultiPanelFigure figure;
  figure.title = "Quadrotor paths at " + FormatNumber(kFastSpeed) + " m/s against the targets";
  figure.columns = 3;
  for (const auto& [x, y, view] : {std::tuple{0, 1, "top view"}, std::tuple{0, 2, "side view"}}) {
    for (Path path : kPaths) {
      const std::string stem = PathName(path) + " " + FormatNumber(kFastSpeed) + " m/s";
      Figure panel;
      panel.title = PathName(path) + ", " + view;
      panel.x_label = "x (m)";
      panel.y_label = y == 1 ? "y (m)" : "z (m)";
      // The same box for every panel, so flat paths show flat and sizes compare.
      panel.equal_aspect = true;
      panel.x_range = AxisRange{-1.25 * kRadius, 1.25 * kRadius};
      const double centre = y == 1 ? 0.0 : kHeight;
      panel.y_range = AxisRange{centre - 1.25 * kRadius, centre + 1.25 * kRadius};
      panel.legend = LegendPosition::kBelow;
      for (const ClosedLoopCaseRun& run : runs) {
        if (CaseStem(run.spec.label) != stem) continue;
        if (panel.series.empty()) {
          Series target = PathSeries(run.result.references, x, y, "target");
          target.style = "dashed";
          target.color = "#000000";
          panel.series.push_back(target);
        }
        panel.series.push_back(
            PathSeries(run.result.outputs, x, y, run.spec.label.substr(stem.size() + 2)));
      }
      figure.panels.push_back(panel);
    }
  }
  return figure;
}

// A horizontal line at a limit over the run.
Series LimitLine(const ClosedLoopCaseRun& run, double value, const std::string& label) {
  Series s{label, {run.result.time.front(), run.result.time.back()}, {value, value}, "dotted",
           "#000000", 1.5};
  return s;
}

// Inputs of every variant of one case against the limits, one panel per input.
MultiPanelFigure InputsFigure(const std::vector<ClosedLoopCaseRun>& runs,
                              const std::string& stem, const InputLimits& limits,
                              const std::vector<std::string>& names) {
  MultiPanelFigure figure;
  figure.title = stem + ": inputs against their limits";
  figure.columns = static_cast<int>(std::min<std::size_t>(names.size(), 2));
  for (std::size_t i = 0; i < names.size(); ++i) {
    Figure panel;
    panel.title = names[i];
    panel.x_label = "time t (s)";
    panel.y_label = names[i];
    panel.legend = LegendPosition::kBelow;
    for (const ClosedLoopCaseRun& run : runs) {
      if (CaseStem(run.spec.label) != stem) continue;
      if (panel.series.empty()) {
        const auto index = static_cast<Eigen::Index>(i);
        panel.series.push_back(LimitLine(run, limits.lower(index), "limits"));
        panel.series.push_back(LimitLine(run, limits.upper(index), ""));
      }
      Series input;
      input.label = run.spec.label.substr(stem.size() + 2);
      input.x = run.result.time;
      for (Eigen::Index row = 0; row < run.result.inputs.rows(); ++row) {
        input.y.push_back(run.result.inputs(row, static_cast<Eigen::Index>(i)));
      }
      panel.series.push_back(input);
    }
    figure.panels.push_back(panel);
  }
  return figure;
}

// The pendulum's tracking error and input of every variant.
MultiPanelFigure PendulumFigure(const std::vector<ClosedLoopCaseRun>& runs,
                                const InputLimits& limits) {
  std::vector<ClosedLoopCaseRun> pendulum;
  for (const ClosedLoopCaseRun& run : runs) {
    if (!IsQuadrotor(run)) pendulum.push_back(run);
  }
  MultiPanelFigure figure = InputsFigure(pendulum, "pendulum", limits, {"input u (torque)"});
  figure.title = "Pendulum-sine case (T = 0.15, alpha = 20): paper law, feed-forward, limits";
  figure.panels.insert(figure.panels.begin(),
                       TrackingErrorFigure("tracking error |r - x1|", pendulum));
  figure.columns = 2;
  return figure;
}

void PrintVariantTable(const std::vector<ClosedLoopCaseRun>& runs,
                       const std::vector<nlohmann::json>& metrics) {
  std::printf("\n%-44s %12s %12s %12s %12s %14s\n", "case", "RMSE", "peak|u1|", "peak|u1'|",
              "violation", "us/step");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const nlohmann::json& m = metrics[i];
    std::printf("%-44s %12.4g %12.4g %12.4g %12.4g %14.1f\n", runs[i].spec.label.c_str(),
                m.at("rmse_position").get<double>(), m.at("peak_abs_input").at(0).get<double>(),
                m.at("peak_abs_input_rate").at(0).get<double>(),
                m.at("limit_violation").get<double>(),
                m.at("wall_microseconds_per_control_step").get<double>());
  }
}

// The limits each case is measured against: its plant's (those of its limited variant).
InputLimits MeasuredLimits(const std::vector<ClosedLoopCase>& cases, const ClosedLoopCase& c) {
  for (const ClosedLoopCase& other : cases) {
    if (other.controller.input_limits.active() && other.plant->name() == c.plant->name()) {
      return other.controller.input_limits;
    }
  }
  return {};
}

void Validate(const StudyOptions& options) {
  if (options.Has("law")) {
    ThrowInvalidArgument("command line", "--law", *options.Text("law"),
                         "unset: variants runs the paper and the feed-forward law itself");
  }
  ValidateStudyCases(Cases(options), options);
}

int Run(const StudyOptions& options) {
  const std::vector<ClosedLoopCase> cases = Cases(options);
  const std::vector<ClosedLoopCaseRun> runs = RunCases(options.study, cases);
  JsonSummary summary(options.study, options.command_line);
  summary.root()["options"] = options.ToJson();
  std::vector<nlohmann::json> metrics;
  for (const ClosedLoopCaseRun& run : runs) {
    nlohmann::json entry = ClosedLoopCaseToJson(run);
    metrics.push_back(VariantMetrics(run, MeasuredLimits(cases, run.spec)));
    entry["variants"] = metrics.back();
    summary.AddCase(entry);
  }
  PrintClosedLoopTable(options.study, runs);
  PrintVariantTable(runs, metrics);

  const std::vector<std::string> csv = WriteCaseCsvFiles(runs, options.out);
  RenderOptions large;
  large.width = 1800;
  large.height = 1100;
  RenderFigure(PathsFigure(runs), options.out / "variants_paths", large);
  const std::string inputs_case = PathName(Path::kFigureEight) + " " +
                                  FormatNumber(kFastSpeed) + " m/s";
  RenderFigure(InputsFigure(runs, inputs_case, MeasuredLimits(cases, cases.back()),
                            {"thrust F (N)", "roll rate p (rad/s)", "pitch rate q (rad/s)",
                             "yaw rate r (rad/s)"}),
               options.out / "variants_inputs", large);
  RenderFigure(PendulumFigure(runs, MeasuredLimits(cases, cases.front())),
               options.out / "variants_pendulum", WideFigureOptions());
  summary.root()["outputs"] =
      OutputFilesJson({"variants_paths", "variants_inputs", "variants_pendulum"}, csv);
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  StudyDescription description;
  description.name = "variants";
  description.summary =
      "The paper's law against the feed-forward law and input limits kept by an "
      "integral control barrier function, on the pendulum-sine case and a quadrotor flying a "
      "horizontal circle, a vertical circle and a figure-eight at two speeds (100 Hz).";
  description.validate = Validate;
  description.setting_groups = StudySettingGroupsWithControllerVariants();
  return RunStudy(argc, argv, description, Run);
}
