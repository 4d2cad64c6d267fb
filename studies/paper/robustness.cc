// Robustness of the lookahead controller: model mismatch, measurement noise and
// input delay, measured with the sweep engine (lookahead/sweep) underneath.
//
// Questions: how do the tracking error E = int_5^tf |r - y| dt and the steady-state error
// (max |r - y| over the last third of the run) of the pendulum_sine case grow when the plant
// differs from the controller's model (pendulum a and b both off by delta, -50 % to +50 %),
// when the sampled state carries Gaussian noise (seeded), and when the input reaches the plant
// a few loop steps late, against alpha and T? Where is the stability boundary T* of the
// simulated Euler loop (and of the continuous loop) under mismatch, for the pendulum at the
// constant target pi/6 and the position example (a off by delta), against the nominal T*?
// For the memoryless cubic y = u^3 + u with dg/du mis-scaled by (1 + delta): the measured
// limsup |r - y| beside Proposition 1's bound sup|r'| / alpha and the mismatched flow's
// (1 + delta) sup|r'| / alpha. Loop: the paper's Euler dt = 0.01 as sampled data (h = dt,
// identical to the plain Euler loop), Euler lookahead with 100 steps.
// Run:    robustness [--out DIR] [--quick] [--threads N]
// Writes: DIR/summary.json (headline cases; every grid under mismatch, mismatch_T, tstar,
//         noise, delay, memoryless), DIR/robustness_mismatch, robustness_tstar,
//         robustness_noise, robustness_delay, robustness_memoryless (.png, .svg), a table on
//         stdout.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/study_options.h"
#include "lookahead/analysis/boundary_search.h"
#include "lookahead/analysis/closed_loop_rest.h"
#include "lookahead/analysis/parameter_grid.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/memoryless_experiment.h"
#include "lookahead/sweep/sweep_runner.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "lookahead/systems/memoryless_plant.h"

namespace {

using namespace lookahead;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 0.01;            // the paper's loop step, also the sample period
constexpr double kErrorStart = 5.0;     // E = int_5^tf |r - y| dt (pendulum_sine's window)
constexpr double kNominalT = 0.2;       // pendulum_sine's (T, alpha) = (0.2, 8) case
constexpr double kNominalAlpha = 8.0;

// The grids of one run (--quick: fewer points, shorter runs, for the golden test).
struct Grids {
  double t_final;
  std::string deltas;      // plant parameters scaled by 1 + delta
  std::string alphas;      // against alpha at T = kNominalT
  std::string horizons;    // against T at alpha = kNominalAlpha
  std::string sigmas;      // noise standard deviations
  std::string seeds;
  std::string delays;      // in loop steps
  int tstar_points;        // T grid of the boundary search
  std::string memoryless_alphas;
};

Grids GridsFor(bool quick) {
  if (quick) {
    return {15.0, "-0.5,0,0.5", "8,20", "0.2,1", "0.001,0.01", "seq:1:2", "0,2,5", 14, "1,20"};
  }
  return {35.0,        "lin:-0.5:0.5:11", "5,8,20", "0.2,0.5,1", "log:1e-4:0.1:7", "seq:1:3",
          "0,1,2,3,5,8", 40,             "1,2,5,10,20"};
}

double Number(const SweepPoint& point, const std::string& field) {
  return *point.Find(field)->number;
}

// The pendulum (a = 1, b = 0.2) tracking pi/6 + (pi/8) sin t, sampled at h = dt: the plant's a
// and b scaled by 1 + delta, the controller's model nominal.
ClosedLoopCase PendulumSineCase(double T, double alpha, double delta, double t_final) {
  ClosedLoopCase c;
  c.label = "pendulum_sine";
  auto model = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.plant = delta == 0.0 ? model
                         : std::make_shared<const InvertedPendulumPlant>(1.0 + delta,
                                                                         0.2 * (1.0 + delta));
  if (delta != 0.0) c.model = model;
  c.reference = std::make_shared<const SinusoidReference>(
      Vector::Constant(1, M_PI / 6.0), Vector::Constant(1, M_PI / 8.0), 1.0);
  c.predictor.horizon = T;
  c.controller.gain = GainSchedule(alpha);
  c.simulation.t_final = t_final;
  c.error_window = {kErrorStart, t_final};
  c.simulation.sample_period = kDt;
  return c;
}

// E, the steady-state error (max |r - y| over the last third) and the peak |u|.
SweepRow TrackingRow(const ClosedLoopCase& c) {
  const ClosedLoopCaseRun run = RunClosedLoopCase(c);
  const SimulationResult& r = run.result;
  double steady = 0.0;
  for (std::size_t i = 0; i < r.sample_count(); ++i) {
    if (r.time[i] < 2.0 * c.simulation.t_final / 3.0) continue;
    const auto row = static_cast<Eigen::Index>(i);
    steady = std::max(steady, (r.references.row(row) - r.outputs.row(row)).norm());
  }
  SweepRow row;
  row.values = {run.metrics.error_integral, run.metrics.diverged ? kNaN : steady,
                run.metrics.peak_abs_input};
  if (run.metrics.diverged) {  // diverged, solver_failure or singular_jacobian: the run's status
    row.status = RunStatusName(r.status);
    row.reason = r.divergence_reason;
  }
  return row;
}

const std::vector<std::string> kTrackingColumns{"error_integral", "steady_state_error",
                                                "peak_abs_input"};

// One grid through the sweep engine on the run's threads.
std::vector<SweepRow> Sweep(const std::vector<std::string>& axes, std::size_t values,
                            const SweepEvaluator& evaluate, int threads) {
  std::vector<SweepAxis> parsed;
  for (const std::string& axis : axes) parsed.push_back(ParseSweepAxis(axis));
  SweepRunOptions options;
  options.threads = threads;
  return RunSweep(SweepGrid(parsed, SweepCombination::kProduct), values, evaluate, options).rows;
}

// The rows of a grid as JSON objects: the point's fields, the status and the named values.
nlohmann::json RowsJson(const std::vector<std::string>& axes,
                        const std::vector<std::string>& columns,
                        const std::vector<SweepRow>& rows) {
  std::vector<SweepAxis> parsed;
  for (const std::string& axis : axes) parsed.push_back(ParseSweepAxis(axis));
  const SweepGrid grid(parsed, SweepCombination::kProduct);
  nlohmann::json json = nlohmann::json::array();
  for (const SweepRow& row : rows) {
    nlohmann::json entry;
    for (const auto& [field, value] : grid.Point(row.index).values) {
      entry[field] = value.is_number() ? nlohmann::json(*value.number) : nlohmann::json(value.text);
    }
    entry["status"] = row.status;
    for (std::size_t i = 0; i < columns.size(); ++i) {
      entry[columns[i]] = std::isfinite(row.values[i]) ? nlohmann::json(row.values[i])
                                                       : nlohmann::json();
    }
    json.push_back(entry);
  }
  return json;
}

// ---- T* under mismatch ---------------------------------------------------------------------

// The stability indicator of the loop at rest at horizon T (NaN where no rest is found).
double Indicator(ClosedLoopCase c, double T, const LoopDiscretization& loop) {
  c.predictor.horizon = T;
  try {
    return StabilityIndicator(loop, Eigenvalues(FindClosedLoopRest(c).jacobian));
  } catch (const std::exception&) {
    return kNaN;
  }
}

// The first T* of the Euler loop and of the continuous loop in [0.1, 4].
SweepRow BoundaryRow(const ClosedLoopCase& c, int points) {
  const std::vector<double> grid = LinearGrid(0.1, 4.0, points);
  BoundarySearchOptions search;
  search.absolute_tolerance = 1e-10;
  SweepRow row;
  const std::vector<LoopDiscretization> loops = {{LoopScheme::kEuler, kDt},
                                                 {LoopScheme::kContinuous, 0.0}};
  for (const LoopDiscretization& loop : loops) {
    const std::vector<Crossing> crossings =
        FindCrossings([&](double T) { return Indicator(c, T, loop); }, grid, search);
    row.values.push_back(crossings.empty() ? kNaN : crossings.front().location);
  }
  if (std::isnan(row.values[0])) {
    row.status = kSweepFailed;
    row.reason = "no crossing of the Euler loop in [0.1, 4]";
  }
  return row;
}

// Pendulum at pi/6 (alpha = 1) or the position example x1 -> 0 with ramp slope 2 (a = -1,
// alpha = 1), the plant's parameters scaled by 1 + delta, the model nominal.
ClosedLoopCase BoundaryCase(const std::string& plant, double delta) {
  ClosedLoopCase c;
  std::shared_ptr<const Plant> model, simulated;
  double target = 0.0;
  if (plant == "pendulum") {
    model = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
    simulated = std::make_shared<const InvertedPendulumPlant>(1.0 + delta, 0.2 * (1.0 + delta));
    target = M_PI / 6.0;
  } else {
    model = std::make_shared<const LtiPlant>(MakePositionWithDrag(-1.0, 2.0));
    simulated = std::make_shared<const LtiPlant>(MakePositionWithDrag(-(1.0 + delta), 2.0));
  }
  c.plant = delta == 0.0 ? model : simulated;
  if (delta != 0.0) c.model = model;
  c.reference = std::make_shared<const ConstantReference>(Vector::Constant(1, target));
  return c;
}

// ---- memoryless plants ---------------------------------------------------------------------

// y = g(u) measured from the plant; dg/du from a model that scales it by (1 + delta).
class MisscaledJacobianPlant final : public MemorylessPlant {
 public:
  MisscaledJacobianPlant(std::shared_ptr<const MemorylessPlant> plant, double delta)
      : plant_(std::move(plant)), scale_(1.0 + delta) {}
  std::string name() const override { return plant_->name() + " (model dg/du x (1+delta))"; }
  int dimension() const override { return plant_->dimension(); }
  void Evaluate(const VectorConstRef& u, VectorRef y) const override { plant_->Evaluate(u, y); }
  void Jacobian(const VectorConstRef& u, MatrixRef jacobian) const override {
    plant_->Jacobian(u, jacobian);
    jacobian *= scale_;
  }

 private:
  std::shared_ptr<const MemorylessPlant> plant_;
  double scale_;
};

// The cubic y = u^3 + u tracking 1 + 0.5 sin t: measured limsup, Proposition 1's bound
// sup|r'| / alpha, the mismatched flow's (1 + delta) sup|r'| / alpha, and the exact limit of
// the continuous flow e' = r' - alpha / (1 + delta) e: |a| / sqrt((alpha / (1 + delta))^2 + 1).
SweepRow MemorylessRow(double alpha, double delta, double t_final) {
  constexpr double kAmplitude = 0.5;
  const auto cubic = std::make_shared<const FunctionMemorylessPlant>(MakeCubicMemorylessPlant(1.0));
  const MisscaledJacobianPlant plant(cubic, delta);
  const SinusoidReference reference(Vector::Constant(1, 1.0), Vector::Constant(1, kAmplitude), 1.0);
  MemorylessFlowSettings settings;
  settings.gain = GainSchedule(alpha);
  settings.t_final = t_final;
  settings.sup_reference_rate = kAmplitude;
  const MemorylessFlowRun run = RunMemorylessFlow(plant, reference, settings);
  const double effective = alpha / (1.0 + delta);
  SweepRow row;
  row.values = {run.limsup_error, run.bound, (1.0 + delta) * run.bound,
                kAmplitude / std::hypot(effective, 1.0)};
  if (run.diverged) {  // the run's status, as the tracking rows'
    row.status = RunStatusName(run.status);
    row.reason = run.divergence_reason;
  }
  return row;
}

// ---- the experiments -----------------------------------------------------------------------

// Every grid of the study, its rows and their JSON.
struct Experiment {
  std::string name;
  std::vector<std::string> axes;
  std::vector<std::string> columns;
  std::vector<SweepRow> rows;
};

std::vector<Experiment> RunExperiments(const Grids& g, int threads) {
  const double tf = g.t_final;
  std::vector<Experiment> experiments = {
      {"mismatch", {"delta=" + g.deltas, "alpha=" + g.alphas}, kTrackingColumns, {}},
      {"mismatch_T", {"delta=" + g.deltas, "T=" + g.horizons}, kTrackingColumns, {}},
      {"noise", {"sigma=" + g.sigmas, "alpha=" + g.alphas, "seed=" + g.seeds}, kTrackingColumns,
       {}},
      {"delay", {"delay=" + g.delays, "alpha=" + g.alphas}, kTrackingColumns, {}},
      {"tstar", {"plant=pendulum,position", "delta=" + g.deltas}, {"euler", "continuous"}, {}},
      {"memoryless", {"delta=-0.5,-0.25,0,0.25,0.5", "alpha=" + g.memoryless_alphas},
       {"limsup_error", "bound", "mismatch_bound", "continuous_limsup"}, {}}};
  const std::vector<SweepEvaluator> evaluators = {
      [&](const SweepPoint& p) {
        return TrackingRow(PendulumSineCase(kNominalT, Number(p, "alpha"), Number(p, "delta"), tf));
      },
      [&](const SweepPoint& p) {
        return TrackingRow(PendulumSineCase(Number(p, "T"), kNominalAlpha, Number(p, "delta"), tf));
      },
      [&](const SweepPoint& p) {
        ClosedLoopCase c = PendulumSineCase(kNominalT, Number(p, "alpha"), 0.0, tf);
        c.simulation.measurement_noise = {Number(p, "sigma"),
                                          static_cast<std::uint64_t>(Number(p, "seed"))};
        return TrackingRow(c);
      },
      [&](const SweepPoint& p) {
        ClosedLoopCase c = PendulumSineCase(kNominalT, Number(p, "alpha"), 0.0, tf);
        c.simulation.input_delay_samples = static_cast<int>(Number(p, "delay"));
        return TrackingRow(c);
      },
      [&](const SweepPoint& p) {
        return BoundaryRow(BoundaryCase(p.Find("plant")->text, Number(p, "delta")),
                           g.tstar_points);
      },
      [&](const SweepPoint& p) {
        return MemorylessRow(Number(p, "alpha"), Number(p, "delta"), tf);
      }};
  for (std::size_t i = 0; i < experiments.size(); ++i) {
    Experiment& e = experiments[i];
    e.rows = Sweep(e.axes, e.columns.size(), evaluators[i], threads);
  }
  return experiments;
}

// The values of `column` over the rows where `fixed` holds, against the axis `x`.
Series SeriesOf(const Experiment& e, const std::string& x, const std::string& column,
                const std::function<bool(const nlohmann::json&)>& fixed,
                const std::string& label) {
  const nlohmann::json rows = RowsJson(e.axes, e.columns, e.rows);
  Series series;
  series.label = label;
  series.style = "linespoints";
  for (const nlohmann::json& row : rows) {
    if (!fixed(row)) continue;
    series.x.push_back(row[x].get<double>());
    series.y.push_back(row[column].is_number() ? row[column].get<double>() : kNaN);
  }
  return series;
}

std::vector<double> AxisValues(const std::string& spec) {
  std::vector<double> values;
  for (const SweepValue& value : ParseSweepAxis("v=" + spec).values) values.push_back(*value.number);
  return values;
}

const Experiment& Find(const std::vector<Experiment>& experiments, const std::string& name) {
  return *std::find_if(experiments.begin(), experiments.end(),
                       [&](const Experiment& e) { return e.name == name; });
}

// Mean of the noise rows over the seeds, per (sigma, alpha).
Series NoiseSeries(const Experiment& noise, double alpha, const Grids& g) {
  const nlohmann::json rows = RowsJson(noise.axes, noise.columns, noise.rows);
  Series series;
  series.label = "alpha = " + FormatSweepNumber(alpha) + " (mean over seeds)";
  series.style = "linespoints";
  for (double sigma : AxisValues(g.sigmas)) {
    double sum = 0.0;
    int count = 0;
    for (const nlohmann::json& row : rows) {
      if (row["sigma"] == sigma && row["alpha"] == alpha && row["error_integral"].is_number()) {
        sum += row["error_integral"].get<double>();
        ++count;
      }
    }
    series.x.push_back(sigma);
    series.y.push_back(count ? sum / count : kNaN);
  }
  return series;
}

Figure MakeFigure(const std::string& title, const std::string& x_label,
                  const std::string& y_label, bool log_x, bool log_y) {
  Figure figure;
  figure.title = title;
  figure.x_label = x_label;
  figure.y_label = y_label;
  figure.log_x = log_x;
  figure.log_y = log_y;
  return figure;
}

void RenderFigures(const std::vector<Experiment>& experiments, const Grids& g,
                   const std::filesystem::path& out) {
  const auto at = [](const char* key, double value) {
    return [key, value](const nlohmann::json& row) { return row[key] == value; };
  };
  MultiPanelFigure mismatch;
  mismatch.title = "pendulum_sine under model mismatch (plant a, b x (1 + delta))";
  Figure by_alpha =
      MakeFigure("T = 0.2", "mismatch delta", "E = int_5^tf |r - y| dt", false, true);
  for (double alpha : AxisValues(g.alphas)) {
    by_alpha.series.push_back(SeriesOf(Find(experiments, "mismatch"), "delta", "error_integral",
                                       at("alpha", alpha), "alpha = " + FormatSweepNumber(alpha)));
  }
  Figure by_T =
      MakeFigure("alpha = 8", "mismatch delta", "E = int_5^tf |r - y| dt", false, true);
  for (double T : AxisValues(g.horizons)) {
    by_T.series.push_back(SeriesOf(Find(experiments, "mismatch_T"), "delta", "error_integral",
                                   at("T", T), "T = " + FormatSweepNumber(T)));
  }
  mismatch.panels = {by_alpha, by_T};
  RenderOptions wide;
  wide.width = 1400;
  wide.height = 600;
  RenderFigure(mismatch, out / "robustness_mismatch", wide);

  Figure tstar = MakeFigure("stability boundary T* under mismatch (alpha = 1)",
                            "mismatch delta", "T* (s)", false, false);
  const Experiment& boundary = Find(experiments, "tstar");
  for (const char* plant : {"pendulum", "position"}) {
    const auto is = [plant](const nlohmann::json& row) { return row["plant"] == plant; };
    tstar.series.push_back(SeriesOf(boundary, "delta", "euler", is,
                                    std::string(plant) + ", Euler loop dt = 0.01"));
    tstar.series.push_back(SeriesOf(boundary, "delta", "continuous", is,
                                    std::string(plant) + ", continuous loop"));
  }
  RenderFigure(tstar, out / "robustness_tstar");

  Figure noise = MakeFigure("pendulum_sine with noise on the sampled state (T = 0.2)",
                            "noise standard deviation sigma", "E (log scale)", true, true);
  for (double alpha : AxisValues(g.alphas)) {
    noise.series.push_back(NoiseSeries(Find(experiments, "noise"), alpha, g));
  }
  RenderFigure(noise, out / "robustness_noise");

  Figure delay = MakeFigure("pendulum_sine with an input delay (T = 0.2)",
                            "delay (loop steps of 0.01 s)", "E (log scale)", false, true);
  for (double alpha : AxisValues(g.alphas)) {
    delay.series.push_back(SeriesOf(Find(experiments, "delay"), "delay", "error_integral",
                                    at("alpha", alpha), "alpha = " + FormatSweepNumber(alpha)));
  }
  RenderFigure(delay, out / "robustness_delay");

  Figure memoryless =
      MakeFigure("memoryless cubic, dg/du x (1 + delta): limsup |r - y| and the bounds", "alpha",
                 "limsup |r - y| (log scale)", true, true);
  const Experiment& flow = Find(experiments, "memoryless");
  for (double delta : {-0.5, 0.0, 0.5}) {
    memoryless.series.push_back(SeriesOf(flow, "alpha", "limsup_error", at("delta", delta),
                                         "measured, delta = " + FormatSweepNumber(delta)));
    Series bound = SeriesOf(flow, "alpha", "mismatch_bound", at("delta", delta),
                            "(1 + delta) sup|r'| / alpha, delta = " + FormatSweepNumber(delta));
    bound.style = "lines";
    memoryless.series.push_back(bound);
  }
  Series proposition = SeriesOf(flow, "alpha", "bound", at("delta", 0.0),
                                "Proposition 1: sup|r'| / alpha");
  proposition.style = "lines";
  proposition.color = "#000000";
  memoryless.series.push_back(proposition);
  RenderFigure(memoryless, out / "robustness_memoryless");
}

// ---- summary and main ----------------------------------------------------------------------

// A few headline cases for the report's table: nominal and +-50 % mismatch at (0.2, 20).
nlohmann::json HeadlineCase(const std::string& label, const ClosedLoopCase& c) {
  ClosedLoopCase spec = c;
  spec.label = label;
  return ClosedLoopCaseToJson(RunClosedLoopCase(spec));
}

int Run(const StudyOptions& options, int threads) {
  const Grids g = GridsFor(options.quick);
  const std::vector<Experiment> experiments = RunExperiments(g, threads);
  JsonSummary summary(options.study, options.command_line);
  summary.root()["options"] = options.ToJson();
  for (double delta : {0.0, -0.5, 0.5}) {
    summary.AddCase(HeadlineCase("mismatch delta = " + FormatSweepNumber(delta) +
                                     ", T = 0.2, alpha = 20",
                                 PendulumSineCase(kNominalT, 20.0, delta, g.t_final)));
  }
  for (const Experiment& e : experiments) {
    summary.root()[e.name] = {{"axes", e.axes},
                              {"columns", e.columns},
                              {"rows", RowsJson(e.axes, e.columns, e.rows)}};
  }
  summary.root()["nominal_tstar_position_continuous"] = 0.5;  // Prop. 2: 1 / (alpha - a)
  RenderFigures(experiments, g, options.out);
  nlohmann::json figures = nlohmann::json::array();
  for (const char* stem : {"robustness_mismatch", "robustness_tstar", "robustness_noise",
                           "robustness_delay", "robustness_memoryless"}) {
    figures.push_back({{"png", std::string(stem) + ".png"}, {"svg", std::string(stem) + ".svg"}});
  }
  summary.root()["outputs"] = {{"figures", figures}, {"csv", nlohmann::json::array()}};
  summary.Write(options.out / "summary.json");
  for (const nlohmann::json& c : summary.cases()) {
    std::cout << c["label"].get<std::string>() << ": E = " << c["metrics"]["error_integral"]
              << "\n";
  }
  for (const nlohmann::json& row : summary.root()["tstar"]["rows"]) {
    std::cout << "T* " << row["plant"].get<std::string>() << " delta = " << row["delta"]
              << ": euler " << row["euler"] << ", continuous " << row["continuous"] << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 0;
  StudyDescription description{"robustness",
                   "Tracking error and T* under model mismatch, measurement noise and input "
                   "delay (pendulum, position example, memoryless cubic), on the sweep engine.",
                   [&](CLI::App& app) {
                     app.add_option("--threads", threads,
                                    "threads of the sweeps (0: all cores; the numbers do not "
                                    "depend on it)")
                         ->capture_default_str()
                         ->check(CLI::Range(0, lookahead::kMaxSweepThreads));
                   },
                   {}};
  // The study runs its own grids with the paper's integrators: every settings flag is refused
  // (exit 2) rather than ignored.
  description.setting_groups = {};
  description.settings_refused_why = "robustness runs its own grids of T and alpha with the "
                                     "paper's integrators (use sweep for other settings)";
  return RunStudy(argc, argv, description,
                  [&](const StudyOptions& options) { return Run(options, threads); });
}
