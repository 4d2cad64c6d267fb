// Platoon of mobile robots (paper Sec. III.C, Figs. 6 and 7), simulated.
//
// Question: does the lookahead Newton-flow controller (T = 0.6, alpha = 45, 30 Hz sampled
// data) bring 8 unicycle robots, started near a circle of radius 28 cm with seeded offsets,
// into a counter-clockwise platoon with a 14 cm chord spacing, and how does previewing the
// references at t + T compare with using them at t? Each case is compared with the closed-form
// steady state of the sampled loop (ComputePlatoonSteadyState).
// Run:    platoon [--out DIR] [--preview t+T|t] [--T T] [--alpha A] [--dt H] [--seed S]
//                 [--leader-speed V] [--speed-limit VMAX] [--robots N] [--quick]
//                 [--lookahead-integrator NAME --lookahead-steps N] [--loop-integrator NAME]
//         (--quick: 4 robots for 8 s, metrics over [5, 8] s)
// Writes: summary.json (cases "preview t+T" and "preview t": params, metrics over the last
//         5 s, closed form), platoon_<case>.csv (one row per controller sample: every robot's
//         point, heading, input and reference, adjacent-pair distances, radial errors),
//         platoon_snapshots.png/.svg (Fig. 6: positions at t = 0, 0.35 t_final = 7 s and
//         t_final = 20 s), platoon_spacing.png/.svg (Fig. 7: |p_i - p_{i-1}| over time with
//         the 14 cm target), and a table on stdout.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/closed_loop_case.h"
#include "common/progress_reporter.h"
#include "common/study_options.h"
#include "lookahead/analysis/platoon_steady_state.h"
#include "lookahead/core/validation.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/simulation/case_settings.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/platoon_geometry.h"
#include "lookahead/simulation/platoon_metrics.h"
#include "lookahead/simulation/platoon_simulator.h"

namespace {

using lookahead::ControllerConfig;
using lookahead::NumberOrNull;
using lookahead::PlatoonConfig;
using lookahead::PlatoonMetrics;
using lookahead::PlatoonResult;
using lookahead::PlatoonSteadyState;

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct StudyFlags {
  double leader_speed = 0.05;
  std::optional<double> speed_limit;
  std::optional<int> robots;
};

struct PlatoonCase {
  std::string label;
  PlatoonConfig config;
  std::array<double, 2> window{};
  PlatoonResult result;
  PlatoonMetrics metrics;
  PlatoonSteadyState steady;
};

nlohmann::json IntegratorJson(const lookahead::IntegratorConfig& config) {
  nlohmann::json j{{"name", config.name}, {"description", lookahead::DescribeIntegrator(config)}};
  if (lookahead::IsFixedStepIntegratorName(config.name)) {
    j["step_size"] = config.step_size ? nlohmann::json(*config.step_size) : nlohmann::json();
    j["step_count"] = config.step_count ? nlohmann::json(*config.step_count) : nlohmann::json();
  } else {
    j["rtol"] = config.rtol;
    j["atol"] = config.atol;
  }
  return j;
}

nlohmann::json StatisticsJson(const lookahead::IntegratorStatistics& s) {
  return {{"calls", s.calls}, {"steps", s.steps}, {"rhs_evaluations", s.rhs_evaluations},
          {"sensitivity_rhs_evaluations", s.sensitivity_rhs_evaluations}};
}

nlohmann::json CaseToJson(const PlatoonCase& c) {
  const PlatoonConfig& p = c.config;
  const PlatoonMetrics& m = c.metrics;
  nlohmann::json params{
      {"plant", "unicycle-point-ahead"},
      {"robots", p.robot_count},
      {"circle_center", {p.circle_center.x(), p.circle_center.y()}},
      {"circle_radius", p.circle_radius},
      {"spacing", p.spacing},
      {"lookahead_distance", p.lookahead_distance},
      {"leader_speed", p.leader_speed},
      {"T", p.T},
      {"alpha", p.alpha},
      {"preview", lookahead::ReferencePreviewName(p.preview)},
      {"controller_rate", p.controller_rate},
      {"dt", p.sample_period()},
      {"sampled_data", true},
      {"loop_integrator", p.loop.name},
      {"lookahead_integrator", p.lookahead.name},
      {"lookahead_steps",
       lookahead::IsFixedStepIntegratorName(p.lookahead.name) && !p.lookahead.step_size
           ? nlohmann::json(p.lookahead.step_count.value_or(100))
           : nlohmann::json()},
      {"derivative_method", "integrator"},
      {"loop", IntegratorJson(p.loop)},
      {"lookahead", IntegratorJson(p.lookahead)},
      {"speed_limit", NumberOrNull(p.speed_limit)},
      {"seed", p.seed},
      {"position_offset_stddev", p.position_offset_stddev},
      {"heading_stddev_deg", p.heading_stddev * 180.0 / kPi},
      {"t_final", p.t_final}};
  nlohmann::json metrics{{"window", {m.window[0], m.window[1]}},
                         {"spacing_error_max", NumberOrNull(m.spacing_error_max)},
                         {"radial_error_max", NumberOrNull(m.radial_error_max)},
                         {"leader_mean_speed", NumberOrNull(m.leader_mean_speed)},
                         {"leader_speed_error", NumberOrNull(m.leader_speed_error)},
                         {"leader_position_error_max", NumberOrNull(m.leader_position_error_max)},
                         {"min_pair_distance", NumberOrNull(m.min_pair_distance)},
                         {"final_pair_distances", lookahead::VectorToJson(m.final_pair_distances)},
                         {"diverged", m.diverged},
                         {"status", lookahead::RunStatusName(c.result.status)},
                         {"divergence_time", NumberOrNull(m.divergence_time)},
                         {"divergence_reason", c.result.divergence_reason},
                         {"peak_abs_input", NumberOrNull(m.peak_abs_input)},
                         {"peak_abs_input_rate", NumberOrNull(m.peak_abs_input_rate)}};
  const PlatoonSteadyState& s = c.steady;
  nlohmann::json closed_form{
      {"note", "steady state of the sampled loop with an exact lookahead, no speed limit"},
      {"radius", s.radius},
      {"radial_error", s.radial_error},
      {"spacing", s.spacing},
      {"spacing_error", s.spacing_error},
      {"leader_chord_speed", s.leader_chord_speed},
      {"leader_phase", s.leader_phase}};
  return {{"label", c.label},
          {"params", params},
          {"metrics", metrics},
          {"closed_form", closed_form},
          {"statistics",
           {{"loop", StatisticsJson(c.result.loop)},
            {"lookahead", StatisticsJson(c.result.lookahead)}}}};
}

void WriteCsv(const PlatoonCase& c, const std::filesystem::path& path) {
  const PlatoonResult& r = c.result;
  const int n = r.robot_count;
  std::vector<std::string> header{"t"};
  for (int i = 1; i <= n; ++i) {
    const std::string s = std::to_string(i);
    for (const char* name : {"px", "py", "theta", "ux", "uy", "rx", "ry"}) {
      header.push_back(std::string(name) + s);
    }
  }
  for (int i = 2; i <= n; ++i) header.push_back("d" + std::to_string(i) + "_" + std::to_string(i - 1));
  for (int i = 1; i <= n; ++i) header.push_back("radial" + std::to_string(i));
  lookahead::CsvTable table(header);
  for (std::size_t j = 0; j < r.sample_count(); ++j) {
    const auto row = static_cast<Eigen::Index>(j);
    std::vector<double> values{r.time[j]};
    for (int i = 0; i < n; ++i) {
      values.push_back(r.points(row, 2 * i));
      values.push_back(r.points(row, 2 * i + 1));
      values.push_back(r.states(row, 3 * i + 2));
      values.push_back(r.inputs(row, 2 * i));
      values.push_back(r.inputs(row, 2 * i + 1));
      values.push_back(r.references(row, 2 * i));
      values.push_back(r.references(row, 2 * i + 1));
    }
    for (int i = 0; i + 1 < n; ++i) values.push_back(r.pair_distances(row, i));
    for (int i = 0; i < n; ++i) values.push_back(r.radial_errors(row, i));
    table.AddRow(values);
  }
  table.WriteCsv(path);
}

// The recorded sample nearest to t.
std::size_t NearestSample(const PlatoonResult& r, double t) {
  std::size_t best = 0;
  for (std::size_t j = 0; j < r.sample_count(); ++j) {
    if (std::abs(r.time[j] - t) < std::abs(r.time[best] - t)) best = j;
  }
  return best;
}

// One snapshot panel: the circle, each robot's body (a segment from its centre to its steered
// point), the followers and the highlighted leader, and the points' paths since `since`.
lookahead::Figure SnapshotPanel(const PlatoonCase& c, double t, double since) {
  const PlatoonResult& r = c.result;
  const PlatoonConfig& p = c.config;
  const int n = r.robot_count;
  const std::size_t j = NearestSample(r, t);
  const std::size_t j0 = NearestSample(r, since);
  lookahead::Figure f;
  char title[96];
  std::snprintf(title, sizeof title, "%s, t = %.3g s", c.label.c_str(), r.time[j]);
  f.title = title;
  f.x_label = "x (cm)";
  f.y_label = "y (cm)";
  f.equal_aspect = true;
  f.legend = lookahead::LegendPosition::kHidden;
  f.vary_dash_types = false;
  const double cm = 100.0;
  lookahead::Series circle{"", {}, {}, "lines", "#999999", 1.0};
  for (int k = 0; k <= 240; ++k) {
    const Eigen::Vector2d q = lookahead::CirclePoint(p.circle_center, p.circle_radius,
                                                     2.0 * kPi * k / 240.0);
    circle.x.push_back(cm * q.x());
    circle.y.push_back(cm * q.y());
  }
  f.series.push_back(circle);
  // Paths since the previous snapshot, one polyline per robot separated by NaN (a single
  // point at t = 0; always present, so that every panel has the same series and markers).
  lookahead::Series paths{"", {}, {}, "lines", "#B0C4DE", 1.0};
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = std::min(j0, j); k <= j; ++k) {
      paths.x.push_back(cm * r.points(static_cast<Eigen::Index>(k), 2 * i));
      paths.y.push_back(cm * r.points(static_cast<Eigen::Index>(k), 2 * i + 1));
    }
    paths.x.push_back(kNaN);
    paths.y.push_back(kNaN);
  }
  f.series.push_back(paths);
  const auto row = static_cast<Eigen::Index>(j);
  lookahead::Series bodies{"", {kNaN}, {kNaN}, "lines", "#333333", 3.0};
  for (int i = 1; i < n; ++i) {
    bodies.x.insert(bodies.x.end(), {cm * r.states(row, 3 * i), cm * r.points(row, 2 * i), kNaN});
    bodies.y.insert(bodies.y.end(),
                    {cm * r.states(row, 3 * i + 1), cm * r.points(row, 2 * i + 1), kNaN});
  }
  f.series.push_back(bodies);
  lookahead::Series followers{"", {}, {}, "points", "#0072B2", 1.0};
  for (int i = 1; i < n; ++i) {
    followers.x.push_back(cm * r.points(row, 2 * i));
    followers.y.push_back(cm * r.points(row, 2 * i + 1));
  }
  if (followers.x.empty()) followers.x = followers.y = {kNaN};
  f.series.push_back(followers);
  // The leader's body drawn thick in its colour (the followers' are dark), then its point.
  lookahead::Series leader_body{"", {cm * r.states(row, 0), cm * r.points(row, 0)},
                                {cm * r.states(row, 1), cm * r.points(row, 1)}, "lines",
                                "#D55E00", 5.0};
  f.series.push_back(leader_body);
  lookahead::Series leader{"", {cm * r.points(row, 0)}, {cm * r.points(row, 1)}, "points",
                           "#D55E00", 1.0};
  f.series.push_back(leader);
  const double extent = cm * (p.circle_radius * 1.3);
  f.x_range = lookahead::AxisRange{cm * p.circle_center.x() - extent,
                                   cm * p.circle_center.x() + extent};
  f.y_range = lookahead::AxisRange{cm * p.circle_center.y() - extent,
                                   cm * p.circle_center.y() + extent};
  return f;
}

lookahead::Figure SpacingPanel(const PlatoonCase& c) {
  const PlatoonResult& r = c.result;
  lookahead::Figure f;
  f.title = "Spacing of adjacent robots, " + c.label;
  f.x_label = "t (s)";
  f.y_label = "|p_i - p_(i-1)| (cm)";
  f.legend = lookahead::LegendPosition::kOutsideRight;
  f.vary_dash_types = false;
  for (int i = 1; i < r.robot_count; ++i) {
    lookahead::Series s;
    s.label = "R" + std::to_string(i + 1) + "-R" + std::to_string(i);
    s.line_width = 1.5;
    for (std::size_t j = 0; j < r.sample_count(); ++j) {
      s.x.push_back(r.time[j]);
      s.y.push_back(100.0 * r.pair_distances(static_cast<Eigen::Index>(j), i - 1));
    }
    f.series.push_back(s);
  }
  lookahead::Series target{"target d", {0.0, c.config.t_final},
                           {100.0 * c.config.spacing, 100.0 * c.config.spacing}, "dashed",
                           "#000000", 2.0};
  f.series.push_back(target);
  return f;
}

// The platoon configuration from the flags (the paper's defaults otherwise).
PlatoonConfig BaseConfig(const StudyFlags& flags, const lookahead::StudyOptions& o) {
  PlatoonConfig base;
  base.robot_count = flags.robots.value_or(o.quick ? 4 : 8);
  base.t_final = o.quick ? 8.0 : 20.0;
  base.leader_speed = flags.leader_speed;
  if (flags.speed_limit) base.speed_limit = *flags.speed_limit;
  if (o.Has("T")) base.T = *o.Number("T");
  if (o.Has("alpha")) base.alpha = *o.Number("alpha");
  if (o.Has("dt")) base.controller_rate = 1.0 / *o.Number("dt");
  if (o.seed) base.seed = *o.seed;
  base.lookahead = o.LookaheadIntegratorConfig(base.lookahead);
  base.loop = o.LoopIntegratorConfig(base.loop);
  if (o.Text("derivative_method").value_or("integrator") != "integrator") {
    lookahead::ThrowInvalidArgument("command line", "--sensitivity", *o.Text("derivative_method"),
                                    "integrator (the platoon's only derivative method)");
  }
  // --rtol and --atol need an adaptive integrator; --dt is the controller_rate's inverse.
  const std::string dt_flag = o.Has("dt") ? "--dt " + *o.Text("dt") : "";
  lookahead::ClosedLoopCase integrators;
  integrators.simulation.loop = base.loop;
  integrators.predictor.lookahead = base.lookahead;
  std::vector<lookahead::GivenSetting> tolerances;
  for (const lookahead::GivenSetting& g : o.settings.given()) {
    if (g.setting->name == "rtol" || g.setting->name == "atol") tolerances.push_back(g);
  }
  try {
    lookahead::RequireSettingsRead(integrators, tolerances);
  } catch (const lookahead::InvalidSettingValue& error) {
    throw std::invalid_argument(std::string("Invalid command line: ") + error.what());
  }
  try {
    lookahead::ValidatePlatoonConfig(base);
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    if (message.find("controller_rate") == std::string::npos || dt_flag.empty()) throw;
    throw std::invalid_argument("Invalid command line: " + dt_flag + ": " + message);
  }
  return base;
}

// One case per preview: simulation, metrics over the window, closed-form steady state.
std::vector<PlatoonCase> RunCases(const PlatoonConfig& base, const std::array<double, 2>& window,
                                  const lookahead::StudyOptions& o) {
  std::vector<std::string> previews{"t+T", "t"};
  if (o.Has("preview")) previews = {*o.Text("preview")};
  std::vector<PlatoonCase> cases;
  lookahead::ProgressReporter progress("platoon", "cases", static_cast<long long>(previews.size()));
  for (const std::string& preview : previews) {
    PlatoonCase c;
    c.label = "preview " + preview;
    c.config = base;
    c.config.preview = lookahead::ParseReferencePreview(preview);
    c.window = window;
    c.result = lookahead::SimulatePlatoon(c.config);
    c.metrics = lookahead::ComputePlatoonMetrics(c.result, c.config, window);
    c.steady = lookahead::ComputePlatoonSteadyState(c.config);
    cases.push_back(std::move(c));
    progress.Advance();
  }
  progress.Finish();
  return cases;
}

// Fig. 6: a row of snapshots per case at 0, 0.35 t_final (7 s) and t_final (20 s); Fig. 7: the
// adjacent-pair distances per case.
void RenderFigures(const std::vector<PlatoonCase>& cases, const PlatoonConfig& base,
                   const std::filesystem::path& out) {
  const std::array<double, 3> times{0.0, 0.35 * base.t_final, base.t_final};
  lookahead::MultiPanelFigure snapshots;
  snapshots.title =
      "Platoon snapshots (orange, thick: leader R1; blue: followers; dark segments: robot body to its "
      "steered point; light: paths since the previous snapshot; grey: the circle; counter-clockwise)";
  snapshots.columns = 3;
  for (const PlatoonCase& c : cases) {
    for (std::size_t k = 0; k < times.size(); ++k) {
      snapshots.panels.push_back(SnapshotPanel(c, times[k], k == 0 ? 0.0 : times[k - 1]));
    }
  }
  lookahead::RenderOptions snapshot_options;
  snapshot_options.width = 1500;
  snapshot_options.height = 520 * static_cast<int>(cases.size()) + 40;
  snapshot_options.font_size = 12;
  lookahead::RenderFigure(snapshots, out / "platoon_snapshots", snapshot_options);

  if (base.robot_count > 1) {
    lookahead::MultiPanelFigure spacing;
    spacing.columns = 1;
    for (const PlatoonCase& c : cases) spacing.panels.push_back(SpacingPanel(c));
    lookahead::RenderOptions spacing_options;
    spacing_options.width = 1100;
    spacing_options.height = 420 * static_cast<int>(cases.size());
    lookahead::RenderFigure(spacing, out / "platoon_spacing", spacing_options);
  }
}

void PrintTable(const std::vector<PlatoonCase>& cases, const PlatoonConfig& base,
                const std::array<double, 2>& window) {
  std::printf("platoon: %d robots, R = %g cm, d = %g cm, v = %g cm/s, T = %g, alpha = %g, "
              "%g Hz; metrics over [%g, %g] s (lengths in cm)\n",
              base.robot_count, 100.0 * base.circle_radius, 100.0 * base.spacing,
              100.0 * base.leader_speed, base.T, base.alpha, base.controller_rate, window[0],
              window[1]);
  std::printf("%-14s %10s %10s %10s %10s %10s %10s %10s %9s\n", "case", "spacing", "(closed)",
              "radial", "(closed)", "lead.lag", "speed.err", "min.pair", "diverged");
  for (const PlatoonCase& c : cases) {
    const PlatoonMetrics& m = c.metrics;
    std::printf("%-14s %10.4g %10.4g %10.4g %10.4g %10.4g %10.4g %10.4g %9s\n", c.label.c_str(),
                100.0 * m.spacing_error_max, 100.0 * std::abs(c.steady.spacing_error),
                100.0 * m.radial_error_max, 100.0 * std::abs(c.steady.radial_error),
                100.0 * m.leader_position_error_max, 100.0 * m.leader_speed_error,
                100.0 * m.min_pair_distance, m.diverged ? "yes" : "no");
  }
  std::printf("(spacing, radial: max errors over the window; (closed): the closed-form steady "
              "state; lead.lag: max |p_1 - r_1(t)|; speed.err in cm/s)\n");
}

int Run(const StudyFlags& flags, const lookahead::StudyOptions& o) {
  const PlatoonConfig base = BaseConfig(flags, o);
  // The metrics window: the last 5 s ([15, 20] s in the paper's run).
  const std::array<double, 2> window{std::max(0.0, base.t_final - 5.0), base.t_final};
  const std::vector<PlatoonCase> cases = RunCases(base, window, o);

  lookahead::JsonSummary summary("platoon", o.command_line);
  summary.root()["options"] = o.ToJson();
  summary.root()["study_options"] = {{"leader_speed", flags.leader_speed},
                                     {"speed_limit", flags.speed_limit
                                                         ? nlohmann::json(*flags.speed_limit)
                                                         : nlohmann::json()},
                                     {"robots", base.robot_count}};
  for (const PlatoonCase& c : cases) {
    summary.AddCase(CaseToJson(c));
    WriteCsv(c, o.out / ("platoon_" + lookahead::Slug(c.label) + ".csv"));
  }
  summary.Write(o.out / "summary.json");
  RenderFigures(cases, base, o.out);
  PrintTable(cases, base, window);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  StudyFlags flags;
  lookahead::StudyDescription description;
  description.name = "platoon";
  description.takes_seed = true;
  description.summary =
      "Platoon of unicycle robots on a circle (paper Sec. III.C, Figs. 6-7): positions at "
      "t = 0, 7, 20 s and the spacing of adjacent robots, previews t+T and t, against the "
      "closed-form steady state.";
  description.add_flags = [&flags](CLI::App& app) {
    app.add_option("--leader-speed", flags.leader_speed,
                   "speed of the leader's reference along the circle in m/s (> 0 "
                   "counter-clockwise, < 0 clockwise)")
        ->capture_default_str();
    app.add_option_function<double>(
        "--speed-limit", [&flags](const double& v) { flags.speed_limit = v; },
        "cap on each robot's linear speed in m/s (> 0; default none, the testbed caps ~0.2)");
    app.add_option_function<int>(
        "--robots", [&flags](const int& n) { flags.robots = n; },
        "number of robots (>= 1; default 8, 4 with --quick)");
  };
  description.validate = [&flags](const lookahead::StudyOptions& o) {
    lookahead::RequireFinite("command line", "--leader-speed", flags.leader_speed);
    if (flags.speed_limit) lookahead::RequirePositive("command line", "--speed-limit", *flags.speed_limit);
    // Each robot adds its own lookahead per controller sample and its state to every
    // recorded sample: 1000 robots already take minutes, 2^31 - 1 allocated 100 MB/s.
    constexpr int kMaxRobots = 1000;
    if (flags.robots && (*flags.robots < 1 || *flags.robots > kMaxRobots)) {
      lookahead::ThrowInvalidArgument("command line", "--robots", std::to_string(*flags.robots),
                                      ">= 1 and <= " + std::to_string(kMaxRobots));
    }
    BaseConfig(flags, o);  // the flags' settings, refused here before anything is written
  };
  return lookahead::RunStudy(argc, argv, description,
                             [&flags](const lookahead::StudyOptions& o) { return Run(flags, o); });
}
