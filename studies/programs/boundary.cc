// boundary CASE.toml: where does the case's closed loop turn stable or unstable.
//
// At the equilibrium (x*, u*) of the case's constant target (its constant [reference], or
// [analysis] target), every crossing T* in [analysis] T_range at the case's alpha, and every
// crossing alpha* in [analysis] alpha_range at the case's T, of the continuous loop and of the
// simulated loop (the case's loop integrator and step, its lookahead integrator and derivative
// method), each confirmed by simulating the loop at 0.98 p* and 1.02 p* (envelope growth rates
// of opposite sign; FindCaseBoundaries / FindCaseBoundariesInAlpha; the continuous loop's
// crossings by an RK4 loop of step 0.005, recorded as confirmation_loop); and the (T, alpha) map
// of the simulated loop's growth rate per unit time with the discrete and continuous
// boundaries drawn over it ([analysis] map_T, map_alpha). A sampled-data case ([simulation]
// sample_period h) adds the sampled loop's rows, with the plant's exact flow between samples and
// with the case's loop integrator (the last, the map's loop): the crossings of the spectral
// radius of the one-sample map at rest through 1.
// A case with a non-constant reference gets the tracking boundary instead
// (FindTrackingBoundaries, tracking_boundary.h): the crossings through 0 of the largest
// finite-time Lyapunov exponent of the case's own loop over [analysis] lyapunov_window (default
// the error window), in T_range at the case's alpha and in alpha_range at its T, each confirmed
// by two perturbed runs at 0.98 p* and 1.02 p*; the (T, alpha) map of that exponent with the
// boundary at rest of the mean target (a sinusoid's offset, [analysis] target when given)
// drawn over it; and that rest boundary's crossings (not simulated) beside the rows.
// Run:    boundary CASE.toml [--out DIR] [--quick] [--T T] [--alpha A] [--loop-integrator NAME]
//         [--dt DT] [--lookahead-integrator NAME] [--lookahead-steps N] [--rtol R] [--atol A]
//         [--sensitivity NAME]   (--quick: 60-point searches, a 20 x 20 map, 30 s checks;
//         tracking: 10-point searches and a 10 x 10 map)
// Writes: DIR/summary.json (equilibrium, boundaries in T and in alpha with their checks, the
//         map's curves), DIR/boundaries.csv, DIR/stability_map.csv,
//         DIR/stability_map.{png,svg}; a table on stdout.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "programs/common/case_program.h"
#include "common/closed_loop_study.h"
#include "programs/common/figure_outputs.h"
#include "common/progress_reporter.h"
#include "common/study_options.h"
#include "lookahead/analysis/case_boundary.h"
#include "lookahead/analysis/closed_loop_stability.h"
#include "lookahead/analysis/parameter_grid.h"
#include "lookahead/analysis/sampled_loop_rest.h"
#include "lookahead/analysis/stability_map.h"
#include "lookahead/analysis/tracking_boundary.h"
#include "lookahead/core/validation.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/case_boundary_report.h"
#include "lookahead/reporting/tracking_boundary_report.h"

namespace {

using namespace lookahead;

// A row is not simulated when its estimated cost (plant right-hand sides) exceeds this.
constexpr double kSimulationBudget = 4e7;
// The continuous loop has no step to simulate: its crossings are confirmed by an RK4 loop of
// this step, whose crossings differ from the continuous ones by O((dt |lambda|)^4), far below
// the 2 % offset of the confirming simulations.
constexpr double kFineLoopStep = 0.005;

// The loop step the case runs with (its step_size, or output_step / step_count).
double LoopStep(const ClosedLoopCase& c) {
  const SimulationConfig resolved = ResolveSimulationConfig(c.simulation);
  if (resolved.loop.step_size) return *resolved.loop.step_size;
  return resolved.output_step / resolved.loop.step_count.value_or(1);
}

// A row's loop in the table and CSV: the integrator, and the sample period when sampled.
std::string LoopLabel(const BoundaryLoop& loop) {
  if (!loop.sample_period) return loop.integrator;
  return loop.integrator + " sampled h=" + FormatNumber(*loop.sample_period);
}

BoundaryRange Quick(BoundaryRange range, int points, bool quick) {
  if (quick) range.points = std::min(range.points, points);
  return range;
}

// The library call's settings: the case's plant, equilibrium, alpha, T, loops and lookahead.
CaseBoundarySpec MakeSpec(const CaseFile& file, bool quick) {
  const ClosedLoopCase& c = file.closed_loop;
  CaseBoundarySpec spec = CaseBoundarySpecAtEquilibrium(file);
  spec.loops = {{"continuous", 0.0}};
  if (c.simulation.sample_period) {
    // The sampled-data loop: with the plant's exact flow between samples, and with the case's
    // loop integrator moving it (the loop the case simulates), last.
    spec.loops.push_back({"continuous", 0.0, c.simulation.sample_period});
    if (LoopSchemeForIntegrator(c.simulation.loop.name) != LoopScheme::kContinuous) {
      spec.loops.push_back({c.simulation.loop.name, LoopStep(c), c.simulation.sample_period});
    }
  } else if (LoopSchemeForIntegrator(c.simulation.loop.name) != LoopScheme::kContinuous) {
    spec.loops.push_back({c.simulation.loop.name, LoopStep(c)});
  }
  spec.lookahead = {c.predictor.lookahead, c.predictor.derivative_method};
  spec.T_range = Quick(file.analysis.T_range, 60, quick);
  spec.alpha_range = Quick(file.analysis.alpha_range, 60, quick);
  spec.confirmation.enabled = true;
  spec.confirmation.t_final = quick ? 30.0 : file.analysis.confirmation_t_final;
  spec.confirmation.fit_start = spec.confirmation.t_final / 3.0;
  spec.confirmation.max_cost = kSimulationBudget;
  return spec;
}

struct StabilityMapResult {
  std::vector<double> T, alpha;
  Matrix growth;  // of the simulated loop (the continuous one for an adaptive loop), 1/s
  std::vector<double> discrete_T, discrete_alpha, continuous_T, continuous_alpha;
};

// The growth rate per unit time of the map's loop at (T, alpha): a plain loop's from the
// eigenvalues of J, a sampled loop's from its one-sample map (sampled_loop_rest.h).
struct MapLoop {
  LoopDiscretization discretization;
  std::optional<BoundaryLoop> sampled;  // set for a sampled-data loop
};

std::function<double(double, double)> GrowthFunction(const ClosedLoopStabilityAnalyzer& prototype,
                                                     const MapLoop& loop) {
  std::shared_ptr<ClosedLoopStabilityAnalyzer> analyzer = prototype.Clone();
  if (!loop.sampled) {
    return [analyzer, loop](double T, double alpha) {
      return analyzer->GrowthRate(loop.discretization, T, alpha);
    };
  }
  auto indicator = std::make_shared<SampledLoopIndicator>(
      analyzer->plant(), analyzer->equilibrium(), loop.sampled->integrator, loop.sampled->dt,
      *loop.sampled->sample_period);
  return [analyzer, indicator](double T, double alpha) {
    return indicator->GrowthRate(*analyzer, T, alpha);
  };
}

// Per alpha column, the crossings in T of the loop's growth rate, refined.
void ColumnCrossings(const ClosedLoopStabilityAnalyzer& prototype, const MapLoop& loop,
                     const StabilityMapResult& map, const Matrix& values,
                     std::vector<double>& curve_T, std::vector<double>& curve_alpha) {
  const std::function<double(double, double)> growth = GrowthFunction(prototype, loop);
  for (std::size_t j = 0; j < map.alpha.size(); ++j) {
    const double alpha = map.alpha[j];
    std::vector<double> column(map.T.size());
    for (std::size_t i = 0; i < map.T.size(); ++i) column[i] = values(i, j);
    BoundarySearchOptions search;
    search.absolute_tolerance = 1e-9;
    for (const Crossing& c : FindCrossingsFromSamples(
             [&](double T) { return growth(T, alpha); }, map.T, column,
             search)) {
      curve_T.push_back(c.location);
      curve_alpha.push_back(alpha);
    }
  }
}

Matrix GrowthGrid(const ClosedLoopStabilityAnalyzer& prototype, const MapLoop& loop,
                  const StabilityMapResult& map, ProgressReporter& progress, long long offset) {
  StabilityMapOptions options;
  options.progress = [&](long long done, long long) { progress.Update(offset + done); };
  return EvaluateOnGrid(map.T, map.alpha,
                        [&]() -> GridFunction { return GrowthFunction(prototype, loop); },
                        options);
}

StabilityMapResult StabilityMap(const CaseBoundarySpec& spec, const CaseFile& file, bool quick,
                                const std::string& study) {
  const CaseAnalysis& a = file.analysis;
  StabilityMapResult map;
  auto axis = [quick](const BoundaryRange& r) {
    const int points = quick ? std::min(r.points, 20) : r.points;
    return r.logarithmic ? LogGrid(r.min, r.max, points) : LinearGrid(r.min, r.max, points);
  };
  map.T = axis(a.map_T);
  map.alpha = axis(a.map_alpha);
  ClosedLoopStabilityAnalyzer analyzer(*spec.plant, *spec.equilibrium, spec.lookahead);
  const BoundaryLoop& simulated = spec.loops.back();
  MapLoop loop{{LoopSchemeForIntegrator(simulated.integrator == "continuous"
                                            ? "cvodes-bdf"
                                            : simulated.integrator),
                 simulated.dt > 0.0 ? simulated.dt : 1.0},
                std::nullopt};
  if (simulated.sample_period) loop.sampled = simulated;
  const MapLoop continuous{{LoopScheme::kContinuous, 1.0}, std::nullopt};
  ProgressReporter progress(study, "map rows (T x alpha)", 2 * static_cast<long long>(map.T.size()));
  map.growth = GrowthGrid(analyzer, loop, map, progress, 0);
  const Matrix abscissa =
      GrowthGrid(analyzer, continuous, map, progress, static_cast<long long>(map.T.size()));
  progress.Finish();
  ColumnCrossings(analyzer, loop, map, map.growth, map.discrete_T, map.discrete_alpha);
  ColumnCrossings(analyzer, continuous, map, abscissa, map.continuous_T, map.continuous_alpha);
  return map;
}

void RenderMap(const StabilityMapResult& map, const CaseFile& file, const CaseBoundarySpec& spec,
               const std::filesystem::path& out, FigureOutputs& figures) {
  const double limit = std::max(1e-6, map.growth.cwiseAbs().maxCoeff());
  HeatMap heat;
  heat.title = file.closed_loop.label + ": growth rate per unit time of the simulated loop (" +
               LoopLabel(spec.loops.back()) + ")\nwhite points: the continuous loop's boundary, "
               "black points: the simulated loop's (rate 0)";
  heat.x_label = "lookahead horizon T (s)";
  heat.y_label = "speed-up alpha";
  heat.colorbar_label = "growth rate (1/s), clipped to +-" + FormatNumber(std::min(limit, 1.0));
  heat.x = map.T;
  heat.y = map.alpha;
  heat.log_x = file.analysis.map_T.logarithmic;
  heat.log_y = file.analysis.map_alpha.logarithmic;
  const double clip = std::min(limit, 1.0);
  heat.z = map.growth.cwiseMax(-clip).cwiseMin(clip);
  heat.z_range = AxisRange{-clip, clip};
  if (!map.continuous_T.empty()) {
    heat.overlays.push_back({"continuous loop T*(alpha)", map.continuous_T, map.continuous_alpha,
                             "points", "#ffffff", 1.5});
  }
  if (!map.discrete_T.empty()) {
    heat.overlays.push_back({"simulated loop T*(alpha)", map.discrete_T, map.discrete_alpha,
                             "points", "#000000", 1.0});
  }
  figures.Render(heat, "stability_map");
  CsvTable csv({"T", "alpha", "growth_rate"});
  for (std::size_t i = 0; i < map.T.size(); ++i) {
    for (std::size_t j = 0; j < map.alpha.size(); ++j) {
      csv.AddRow({map.T[i], map.alpha[j], map.growth(i, j)});
    }
  }
  csv.WriteCsv(out / "stability_map.csv");
}

// The continuous rows' checks, from the same search on an RK4 loop of step kFineLoopStep (the
// library simulates fixed-step loops only): each crossing takes the check of the fine loop's
// crossing within 1 % of it.
void ConfirmContinuousCrossings(const CaseBoundarySpec& spec, std::vector<CaseBoundaryRow>& rows) {
  CaseBoundarySpec fine = spec;
  fine.loops = {{"rk4", kFineLoopStep}};
  const CaseBoundaryRow in_T = FindCaseBoundaries(fine).front();
  const CaseBoundaryRow in_alpha = FindCaseBoundariesInAlpha(fine).front();
  for (CaseBoundaryRow& row : rows) {
    if (row.loop.integrator != "continuous" || row.loop.sample_period) continue;
    const CaseBoundaryRow& proxy = row.parameter == BoundaryParameter::kHorizon ? in_T : in_alpha;
    for (std::size_t i = 0; i < row.crossings.size(); ++i) {
      for (std::size_t j = 0; j < proxy.crossings.size(); ++j) {
        const double p = row.crossings[i].location, q = proxy.crossings[j].location;
        if (std::abs(p - q) <= 0.01 * p) row.checks[i] = proxy.checks[j];
      }
    }
  }
}


// boundaries.csv and the stdout table: one line per crossing.
void WriteBoundaries(const std::vector<CaseBoundaryRow>& rows, const std::filesystem::path& path) {
  CsvTable csv({"parameter", "loop", "dt", "p_star", "direction", "below", "growth_below",
                "above", "growth_above", "confirmed"});
  std::printf("%-6s %-26s %10s %20s %10s %10s\n", "param", "loop", "dt", "p*", "direction",
              "confirmed");
  for (const CaseBoundaryRow& row : rows) {
    const std::string parameter = BoundaryParameterName(row.parameter);
    for (std::size_t i = 0; i < row.crossings.size(); ++i) {
      const CrossingCheck& check = row.checks[i];
      const double confirmed = check.simulated ? (check.confirmed ? 1.0 : 0.0) : std::nan("");
      csv.AddMixedRow({parameter, LoopLabel(row.loop), row.loop.dt, row.crossings[i].location,
                       static_cast<double>(row.crossings[i].direction), check.below,
                       check.growth_rate_below, check.above, check.growth_rate_above,
                       confirmed});
      std::printf("%-6s %-26s %10g %20.14g %10s %10s\n", parameter.c_str(),
                  LoopLabel(row.loop).c_str(), row.loop.dt, row.crossings[i].location,
                  row.crossings[i].direction > 0 ? "unstable" : "stable",
                  check.simulated ? (check.confirmed ? "yes" : "NO") : "not run");
    }
  }
  csv.WriteCsv(path);
}

int Run(const StudyOptions& options, const CaseProgram& program) {
  const CaseFile& file = program.file();
  const CaseBoundarySpec spec = MakeSpec(file, options.quick);
  std::vector<CaseBoundaryRow> rows = FindCaseBoundaries(spec);
  for (CaseBoundaryRow& row : FindCaseBoundariesInAlpha(spec)) rows.push_back(std::move(row));
  ConfirmContinuousCrossings(spec, rows);
  const StabilityMapResult map = StabilityMap(spec, file, options.quick, options.study);

  JsonSummary summary(options.study, options.command_line);
  program.Describe(summary, options);
  summary.root()["equilibrium"] = {{"target", VectorToJson(spec.target)},
                                   {"x", VectorToJson(spec.equilibrium->x)},
                                   {"u", VectorToJson(spec.equilibrium->u)}};
  summary.root()["boundaries"] = nlohmann::json::array();
  for (const CaseBoundaryRow& row : rows) {
    nlohmann::json json = CaseBoundaryRowToJson(row);
    if (row.loop.integrator == "continuous" && !row.loop.sample_period) {
      json["confirmation_loop"] = "rk4 dt=" + FormatNumber(kFineLoopStep);
    }
    summary.root()["boundaries"].push_back(json);
  }
  summary.root()["map"] = {{"T", map.T},
                           {"alpha", map.alpha},
                           {"simulated_loop", spec.loops.back().integrator},
                           {"simulated_loop_sample_period",
                            spec.loops.back().sample_period
                                ? nlohmann::json(*spec.loops.back().sample_period)
                                : nlohmann::json()},
                           {"discrete_T_star", map.discrete_T},
                           {"discrete_alpha", map.discrete_alpha},
                           {"continuous_T_star", map.continuous_T},
                           {"continuous_alpha", map.continuous_alpha}};
  WriteBoundaries(rows, options.out / "boundaries.csv");
  FigureOutputs figures(options.study, options.out);
  RenderMap(map, file, spec, options.out, figures);
  summary.root()["outputs"] =
      OutputFilesJson(figures.drawn(), {"boundaries.csv", "stability_map.csv"});
  summary.root()["figures_not_drawn"] = figures.NotDrawnJson();
  summary.Write(options.out / "summary.json");
  return 0;
}

// ---- The tracking boundary of a case with a non-constant reference.

// Each point is a run of the case's length with its linearisation: --quick keeps few.
constexpr int kQuickTrackingPoints = 10;

TrackingBoundarySpec MakeTrackingSpec(const CaseFile& file, bool quick) {
  const ClosedLoopCase& c = file.closed_loop;
  TrackingBoundarySpec spec;
  spec.base = c;
  spec.window = file.analysis.lyapunov_window.value_or(ErrorWindowOf(c));
  spec.alpha = c.controller.gain.final_alpha();
  spec.T = c.predictor.horizon;
  spec.T_range = Quick(file.analysis.T_range, kQuickTrackingPoints, quick);
  spec.alpha_range = Quick(file.analysis.alpha_range, kQuickTrackingPoints, quick);
  spec.confirmation.fit_start = spec.window[0];
  return spec;
}

// The rest analysis at the mean target: the case's loops as MakeSpec, no confirmation.
CaseBoundarySpec MeanTargetSpec(const CaseFile& file, const Vector& target, bool quick) {
  CaseFile at_rest = file;
  at_rest.analysis.target = target;
  CaseBoundarySpec spec = MakeSpec(at_rest, quick);
  spec.confirmation.enabled = false;
  return spec;
}

std::vector<double> TrackingAxis(const BoundaryRange& r, bool quick) {
  const int points = quick ? std::min(r.points, kQuickTrackingPoints) : r.points;
  return r.logarithmic ? LogGrid(r.min, r.max, points) : LinearGrid(r.min, r.max, points);
}

void RenderTrackingMap(const CaseFile& file, const std::vector<double>& T,
                       const std::vector<double>& alpha, const Matrix& exponent,
                       const StabilityMapResult& rest, const std::filesystem::path& out,
                       FigureOutputs& figures) {
  const double clip = std::min(std::max(1e-6, exponent.cwiseAbs().maxCoeff()), 1.0);
  HeatMap heat;
  heat.title = file.closed_loop.label + ": largest Lyapunov exponent along the reference"
               "\nwhite/black points: the boundary at rest of the mean target "
               "(continuous / simulated loop)";
  heat.x_label = "lookahead horizon T (s)";
  heat.y_label = "speed-up alpha";
  heat.colorbar_label = "lambda_1 (1/s), clipped to +-" + FormatNumber(clip);
  heat.x = T;
  heat.y = alpha;
  heat.log_x = file.analysis.map_T.logarithmic;
  heat.log_y = file.analysis.map_alpha.logarithmic;
  heat.z = exponent.cwiseMax(-clip).cwiseMin(clip);
  heat.z_range = AxisRange{-clip, clip};
  if (!rest.continuous_T.empty()) {
    heat.overlays.push_back({"at rest, continuous loop", rest.continuous_T, rest.continuous_alpha,
                             "points", "#ffffff", 1.5});
  }
  if (!rest.discrete_T.empty()) {
    heat.overlays.push_back({"at rest, simulated loop", rest.discrete_T, rest.discrete_alpha,
                             "points", "#000000", 1.0});
  }
  figures.Render(heat, "tracking_map");
  CsvTable csv({"T", "alpha", "largest_exponent"});
  for (std::size_t i = 0; i < T.size(); ++i) {
    for (std::size_t j = 0; j < alpha.size(); ++j) csv.AddRow({T[i], alpha[j], exponent(i, j)});
  }
  csv.WriteCsv(out / "tracking_map.csv");
}

void WriteTrackingBoundaries(const std::vector<TrackingBoundaryRow>& rows,
                             const std::filesystem::path& path) {
  CsvTable csv({"parameter", "alpha", "T", "p_star", "direction", "below", "growth_below",
                "exponent_below", "above", "growth_above", "exponent_above", "confirmed"});
  std::printf("tracking boundary (largest Lyapunov exponent through 0):\n");
  std::printf("%-6s %10s %10s %16s %10s %12s %12s %10s\n", "param", "alpha", "T", "p*",
              "direction", "rate below", "rate above", "confirmed");
  for (const TrackingBoundaryRow& row : rows) {
    const std::string parameter = BoundaryParameterName(row.parameter);
    for (std::size_t i = 0; i < row.crossings.size(); ++i) {
      const TrackingCrossingCheck& c = row.checks[i];
      csv.AddMixedRow({parameter, row.alpha, row.T, row.crossings[i].location,
                       static_cast<double>(row.crossings[i].direction), c.below,
                       c.growth_rate_below, c.exponent_below, c.above, c.growth_rate_above,
                       c.exponent_above, c.simulated ? (c.confirmed ? 1.0 : 0.0) : std::nan("")});
      std::printf("%-6s %10g %10g %16.10g %10s %12.4g %12.4g %10s\n", parameter.c_str(),
                  row.alpha, row.T, row.crossings[i].location,
                  row.crossings[i].direction > 0 ? "lost" : "tracks", c.growth_rate_below,
                  c.growth_rate_above, c.simulated ? (c.confirmed ? "yes" : "NO") : "not run");
    }
  }
  csv.WriteCsv(path);
}

int RunTracking(const StudyOptions& options, const CaseProgram& program) {
  const CaseFile& file = program.file();
  const TrackingBoundarySpec spec = MakeTrackingSpec(file, options.quick);
  const std::vector<TrackingBoundaryRow> rows = FindTrackingBoundaries(spec);
  const Vector mean = file.analysis.target ? *file.analysis.target
                                           : TrackingMeanTarget(spec.base, spec.window);
  const CaseBoundarySpec rest = MeanTargetSpec(file, mean, options.quick);
  std::vector<CaseBoundaryRow> rest_rows = FindCaseBoundaries(rest);
  for (CaseBoundaryRow& row : FindCaseBoundariesInAlpha(rest)) rest_rows.push_back(std::move(row));
  const StabilityMapResult rest_map = StabilityMap(rest, file, options.quick, options.study);
  const std::vector<double> map_T = TrackingAxis(file.analysis.map_T, options.quick);
  const std::vector<double> map_alpha = TrackingAxis(file.analysis.map_alpha, options.quick);
  const Matrix exponent = LargestTrackingExponentMap(spec.base, spec.window, map_T, map_alpha);

  JsonSummary summary(options.study, options.command_line);
  program.Describe(summary, options);
  summary.root()["lyapunov_window"] = spec.window;
  summary.root()["mean_target"] = VectorToJson(mean);
  summary.root()["tracking_boundaries"] = nlohmann::json::array();
  for (const TrackingBoundaryRow& row : rows) {
    summary.root()["tracking_boundaries"].push_back(TrackingBoundaryRowToJson(row));
  }
  summary.root()["rest_boundaries"] = nlohmann::json::array();
  for (const CaseBoundaryRow& row : rest_rows) {
    summary.root()["rest_boundaries"].push_back(CaseBoundaryRowToJson(row));
  }
  nlohmann::json lambda = nlohmann::json::array();
  for (Eigen::Index i = 0; i < exponent.rows(); ++i) {
    nlohmann::json line = nlohmann::json::array();
    for (Eigen::Index j = 0; j < exponent.cols(); ++j) line.push_back(NumberOrNull(exponent(i, j)));
    lambda.push_back(line);
  }
  summary.root()["tracking_map"] = {{"T", map_T},
                                    {"alpha", map_alpha},
                                    {"largest_exponent", lambda},
                                    {"rest_discrete_T_star", rest_map.discrete_T},
                                    {"rest_discrete_alpha", rest_map.discrete_alpha},
                                    {"rest_continuous_T_star", rest_map.continuous_T},
                                    {"rest_continuous_alpha", rest_map.continuous_alpha}};
  WriteTrackingBoundaries(rows, options.out / "tracking_boundaries.csv");
  std::printf("at rest at the mean target %s:\n", FormatNumber(mean[0]).c_str());
  WriteBoundaries(rest_rows, options.out / "boundaries.csv");
  FigureOutputs figures(options.study, options.out);
  RenderTrackingMap(file, map_T, map_alpha, exponent, rest_map, options.out, figures);
  summary.root()["outputs"] = OutputFilesJson(
      figures.drawn(), {"tracking_boundaries.csv", "boundaries.csv", "tracking_map.csv"});
  summary.root()["figures_not_drawn"] = figures.NotDrawnJson();
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

// The stability analysis linearises the paper's law u' = alpha G_u^{-1} e solved by LU, without
// input limits (closed_loop_stability.h): any other controller variant is refused, by the flag
// that set it or else by the file's key, rather than analysed as the paper's loop.
void RefuseControllerVariants(const CaseFile& file, const StudyOptions& options) {
  const ClosedLoopCase& c = file.closed_loop;
  const char* const kWhy = "boundary's stability analysis (the closed-loop Jacobian at the "
                           "equilibrium, and its confirming simulations) models the paper's law "
                           "u' = alpha (dg/du)^{-1} e with the LU step and no input limits";
  // `given`: the flag's text when the flag set it, else the setting comes from the file's key.
  auto refuse = [&](bool differs, const std::optional<std::string>& given, const std::string& flag,
                    const std::string& key, const std::string& value) {
    if (!differs) return;
    if (given) {
      throw std::invalid_argument("Invalid command line: " + flag + " " + *given + ": " + kWhy +
                                  "; drop the flag");
    }
    file.Fail(key, value + ": " + kWhy + "; remove the key to analyse the paper's loop");
  };
  refuse(c.controller.law != ControlLaw::kPaper, options.Text("law"), "--law", "controller.law",
         ControlLawName(c.controller.law));
  refuse(c.controller.newton.method != NewtonStepConfig::Method::kLu, options.Text("newton"),
         "--newton", "controller.newton", NewtonStepMethodName(c.controller.newton.method));
  refuse(c.controller.input_limits.active(), options.Text("input_limits"), "--input-limits",
         "controller.input_limits", DescribeInputLimits(c.controller.input_limits));
}

int main(int argc, char** argv) {
  CaseProgram program({{"--preview", "the target of an equilibrium is constant"},
                       {"--seed", "nothing in boundary is random"}});
  auto validate = [&](const StudyOptions& options) {
    program.Load(options);
    const CaseFile& file = program.file();
    if (!file.memoryless_plant) RefuseControllerVariants(file, options);
    if (file.memoryless_plant) {
      file.Fail("plant.type", "boundary needs a plant with state and a lookahead");
    }
    if (file.constant_reference) CaseEquilibriumTarget(file);
  };
  return RunStudy(
      argc, argv,
      program.Description(
          "boundary",
          "boundary CASE.toml: every stability crossing T* (and alpha*) of the continuous and "
          "the simulated loop at the equilibrium of the case's constant target, confirmed by "
          "simulation, and the (T, alpha) map with both boundaries. The analysis "
          "models the paper's law: the controller variants (law, newton, input limits) are "
          "refused. A case with a non-constant reference gets the tracking boundary: the "
          "crossings of the largest Lyapunov exponent along the reference through 0, confirmed "
          "by perturbed runs, and its (T, alpha) map with the boundary at rest of the mean "
          "target.",
          validate),
      [&](const StudyOptions& options) {
        return program.file().constant_reference ? Run(options, program)
                                                 : RunTracking(options, program);
      });
}
