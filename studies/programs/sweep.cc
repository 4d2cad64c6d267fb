// A case file over a parameter grid, on all cores or over MPI ranks.
//
// Question: how does a case's tracking error (or its stability boundary T*) change over a
// grid of its settings: horizon, gain, steps, tolerances, plant parameters, initial state,
// integrators, model mismatch, noise and delay (lookahead/sweep/case_sweep.h lists the fields)?
// Run:    sweep CASE.toml --grid FIELD=VALUES [--grid ...] [--zip] [--what metrics|boundary]
//           [--threads N] [--checkpoint FILE] [--out DIR] [shared flags override the file]
//         mpirun -np N sweep CASE.toml --grid ...   (rank 0 hands out points and writes)
//         VALUES: a,b,c | lin:FIRST:LAST:N | log:FIRST:LAST:N | seq:FIRST:LAST[:STEP]
// Writes: DIR/sweep.csv (one row per point in grid order: index, the fields, status, the
//         values, reason), DIR/summary.json (case file, grid, counts, ranks, threads), and for
//         a one- or two-dimensional numeric grid DIR/sweep.{png,svg}. Rows are checkpointed to
//         --checkpoint (default DIR.checkpoint) as they finish; the same command started again
//         computes only the missing points; the checkpoint is deleted once DIR is written.
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/closed_loop_case.h"
#include "programs/common/figure_outputs.h"
#include "common/study_options.h"
#include "lookahead/cases/case_file.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/sweep/case_sweep.h"
#include "lookahead/sweep/mpi_launch.h"
#include "lookahead/sweep/sweep_runner.h"
#include "lookahead/sweep/sweep_table.h"
#ifdef LOOKAHEAD_SWEEP_WITH_MPI
#include "lookahead/sweep/mpi_sweep_runner.h"
#endif

namespace {

using namespace lookahead;

// The command line beyond the shared flags.
struct SweepFlags {
  std::string case_path;
  std::vector<std::string> grids;
  bool zip = false;
  std::string what = "metrics";
  int threads = 0;
  std::string checkpoint;
};

// What validation built, for the body.
struct SweepSetup {
  std::optional<CaseSweep> sweep;
  std::optional<SweepGrid> grid;
  std::filesystem::path checkpoint;
  std::string fingerprint;
};

void AddFlags(CLI::App& app, SweepFlags& flags) {
  app.add_option("case", flags.case_path, "the case file (TOML)")->required();
  app.add_option("--grid", flags.grids,
                 "FIELD=VALUES, repeatable (a product of the axes, the first slowest); VALUES: "
                 "a,b,c | lin:FIRST:LAST:N | log:FIRST:LAST:N | seq:FIRST:LAST[:STEP]")
      ->required()
      ->allow_extra_args(false);  // one spec per --grid, so CASE.toml may follow it
  app.add_flag("--zip", flags.zip, "combine the axes element by element instead of a product");
  app.add_option("--what", flags.what, "what each point computes: metrics or boundary")
      ->capture_default_str();
  app.add_option("--threads", flags.threads,
                 "evaluation threads per process (0: all cores, under mpirun the cores over the "
                 "ranks of the machine)")
      ->capture_default_str();
  app.add_option("--checkpoint", flags.checkpoint,
                 "the checkpoint file (default: the --out directory's name + .checkpoint)");
}

void Validate(const StudyOptions& options, const SweepFlags& flags, SweepSetup& setup) {
  if (options.quick) {
    throw std::invalid_argument("Invalid command line: --quick: sweep has no quick mode");
  }
  if (options.seed) {
    throw std::invalid_argument("Invalid command line: --seed: sweep seeds by the grid "
                                "(--grid noise.seed=seq:1:10)");
  }
  try {
    ValidateSweepThreads(flags.threads);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("Invalid command line: --threads " +
                                std::to_string(flags.threads) + ": " + error.what());
  }
  std::vector<SweepAxis> axes;
  for (const std::string& spec : flags.grids) axes.push_back(ParseSweepAxis(spec));
  setup.grid.emplace(std::move(axes),
                     flags.zip ? SweepCombination::kZip : SweepCombination::kProduct);
  const CaseSweepWhat what = ParseCaseSweepWhat(flags.what);
  setup.sweep.emplace(LoadCaseFile(flags.case_path), what, options.settings);
  // The file was checked when loaded: a case it gives that the shared flags make invalid is
  // the flags' fault, named as such ("--dt 1e+12"), before any grid field is blamed.
  if (!options.settings.empty()) {
    ValidateCasesForFlags({ApplyStudyOptions(setup.sweep->file().closed_loop, options)}, options);
  }
  // A flag or a grid value that leaves a setting unread (--rtol where every integrator is
  // fixed-step, --newton lu over the file's newton_damping) is refused by CheckGrid, at the
  // first point and at every choice of the grid's integrators; so is a grid field that sets
  // what a flag sets.
  setup.sweep->CheckGrid(*setup.grid);
  // Beside --out, not inside it: --out is replaced whole when the run's outputs go in place.
  std::filesystem::path out = options.out_requested.lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  setup.checkpoint = flags.checkpoint.empty() ? std::filesystem::path(out.string() + ".checkpoint")
                                              : std::filesystem::path(flags.checkpoint);
  setup.fingerprint = "case fnv1a64 " + SweepTextDigest(setup.sweep->file().text) + "; what " +
                      flags.what + "; " + setup.grid->Describe() + "; overrides " +
                      CaseOverridesToJson(options.settings).dump();
}

// The first numeric column of interest: the error integral, or the simulated loop's first T*.
std::size_t FigureColumn(const CaseSweep& sweep) {
  return sweep.what() == CaseSweepWhat::kMetrics ? 0 : 1 + kCaseSweepCrossings + 1;
}

bool NumericIncreasing(const SweepAxis& axis) {
  for (std::size_t i = 0; i < axis.values.size(); ++i) {
    if (!axis.values[i].is_number()) return false;
    if (i > 0 && !(*axis.values[i].number > *axis.values[i - 1].number)) return false;
  }
  return axis.values.size() >= 2;
}

bool IsLogAxis(const SweepAxis& axis) { return axis.spec.rfind("log:", 0) == 0; }

// Rows of runs that stopped early (diverged, solver failure, singular dg/du), values kept.
std::size_t StoppedEarlyCount(const std::vector<SweepRow>& rows) {
  std::size_t count = 0;
  for (const SweepRow& row : rows) count += SweepRowStoppedEarly(row.status);
  return count;
}

// A line chart for a one-dimensional grid, a heat map for a two-dimensional product; returns
// the reason there is none ("" when drawn): other grids, non-numeric axes, or a figure that
// could not be drawn (the rows are written all the same).
std::string RenderSweepFigure(const SweepGrid& grid, const CaseSweep& sweep,
                              const std::vector<SweepRow>& rows, FigureOutputs& figures) {
  const std::string kNotAGrid = "the grid is not a 1-D or 2-D grid of increasing numbers";
  const auto drawn = [&](bool ok) {
    return ok ? std::string() : "not drawn: " + figures.NotDrawnJson().at("sweep").get<std::string>();
  };
  const std::size_t column = FigureColumn(sweep);
  const std::string name = sweep.columns()[column];
  const bool positive = sweep.what() == CaseSweepWhat::kMetrics;
  if (grid.dimension() == 1) {
    const SweepAxis& axis = grid.axes().front();
    if (!NumericIncreasing(axis)) return kNotAGrid;
    Figure figure;
    figure.title = "sweep of " + sweep.file().source + ": " + name + " against " + axis.field;
    figure.x_label = axis.field;
    figure.y_label = name;
    figure.log_x = IsLogAxis(axis);
    figure.log_y = positive;
    // Diverged points (metrics up to the divergence) apart, as points: not on the line.
    Series series, diverged;
    series.label = name;
    series.style = "linespoints";
    diverged.label = name + " of diverged points (up to the divergence)";
    diverged.style = "points";
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double value = rows[i].values[column];
      const double shown = positive && !(value > 0.0) ? kNaN : value;
      const bool is_diverged = SweepRowStoppedEarly(rows[i].status);
      series.x.push_back(*axis.values[i].number);
      series.y.push_back(is_diverged ? kNaN : shown);
      diverged.x.push_back(*axis.values[i].number);
      diverged.y.push_back(is_diverged ? shown : kNaN);
    }
    figure.series.push_back(series);
    if (positive && StoppedEarlyCount(rows) > 0) figure.series.push_back(diverged);
    return drawn(figures.Render(figure, "sweep"));
  }
  if (grid.dimension() != 2) return kNotAGrid;
  const SweepAxis& first = grid.axes()[0];
  const SweepAxis& second = grid.axes()[1];
  if (!NumericIncreasing(first) || !NumericIncreasing(second)) return kNotAGrid;
  HeatMap map;
  map.title = "sweep of " + sweep.file().source + ": " + name +
              (positive ? "\nblank: diverged or failed points" : "");
  map.x_label = first.field;
  map.y_label = second.field;
  map.colorbar_label = name;
  map.log_x = IsLogAxis(first);
  map.log_y = IsLogAxis(second);
  map.log_z = positive;
  for (const SweepValue& v : first.values) map.x.push_back(*v.number);
  for (const SweepValue& v : second.values) map.y.push_back(*v.number);
  map.z.resize(static_cast<Eigen::Index>(map.x.size()), static_cast<Eigen::Index>(map.y.size()));
  for (std::size_t i = 0; i < map.x.size(); ++i) {
    for (std::size_t j = 0; j < map.y.size(); ++j) {
      const SweepRow& row = rows[i * map.y.size() + j];
      const bool blank = positive && SweepRowStoppedEarly(row.status);
      map.z(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          blank ? std::numeric_limits<double>::quiet_NaN() : row.values[column];
    }
  }
  return drawn(figures.Render(map, "sweep"));
}

nlohmann::json GridJson(const SweepGrid& grid) {
  nlohmann::json axes = nlohmann::json::array();
  for (const SweepAxis& axis : grid.axes()) {
    nlohmann::json values = nlohmann::json::array();
    for (const SweepValue& value : axis.values) values.push_back(value.text);
    axes.push_back({{"field", axis.field}, {"spec", axis.spec}, {"values", values}});
  }
  return {{"description", grid.Describe()},
          {"combination", grid.combination() == SweepCombination::kZip ? "zip" : "product"},
          {"points", grid.size()},
          {"axes", axes}};
}

nlohmann::json CountsJson(const SweepResult& result) {
  std::size_t ok = 0, diverged = 0, solver_failure = 0, singular_jacobian = 0, failed = 0;
  for (const SweepRow& row : result.rows) {
    ok += row.status == kSweepOk;
    diverged += row.status == kSweepDiverged;
    solver_failure += row.status == kSweepSolverFailure;
    singular_jacobian += row.status == kSweepSingularJacobian;
    failed += row.status == kSweepFailed;
  }
  return {{"ok", ok}, {"diverged", diverged}, {"solver_failure", solver_failure},
          {"singular_jacobian", singular_jacobian}, {"failed", failed},
          {"resumed", result.resumed}, {"computed", result.computed},
          {"ranks", result.ranks}, {"threads_per_rank", result.threads}};
}

void WriteOutputs(const StudyOptions& options, const SweepSetup& setup,
                  const SweepResult& result) {
  const CaseSweep& sweep = *setup.sweep;
  WriteSweepCsv(options.out / "sweep.csv", *setup.grid, sweep.columns(), result.rows);
  FigureOutputs figures(options.study, options.out);
  const std::string no_figure = RenderSweepFigure(*setup.grid, sweep, result.rows, figures);
  JsonSummary summary(options.study, options.command_line);
  summary.root()["options"] = options.ToJson();
  summary.root()["case_file"] = CaseFileToJson(sweep.file());
  summary.root()["overrides"] = CaseOverridesToJson(options.settings);
  summary.root()["what"] = CaseSweepWhatName(sweep.what());
  summary.root()["grid"] = GridJson(*setup.grid);
  summary.root()["columns"] = sweep.columns();
  summary.root()["counts"] = CountsJson(result);
  summary.root()["figure"] = no_figure.empty() ? nlohmann::json("sweep")
                                               : nlohmann::json("none: " + no_figure);
  summary.Write(options.out / "summary.json");
  std::cout << "sweep: " << result.rows.size() << " points (" << result.resumed
            << " from the checkpoint), " << CountsJson(result).dump() << "\n";
}

// The load-balance line of this process's threads on stderr (for the speed measurements).
void PrintWorkers(int rank, const SweepResult& result) {
  const std::string line = SweepWorkersLine("sweep", rank, result.workers);
  if (!line.empty()) std::cerr << line << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  SweepFlags flags;
  SweepSetup setup;
  const int launched = MpiLaunchedWorldSize();
#ifdef LOOKAHEAD_SWEEP_WITH_MPI
  std::optional<MpiSession> session;
  if (launched > 0) session.emplace(argc, argv);
  const bool writer = !session || session->rank() == 0;
#else
  if (launched > 1) {
    std::cerr << "sweep: started as one of " << launched
              << " MPI ranks, but built without MPI (install libopenmpi-dev and rebuild)\n";
    return 2;
  }
  const bool writer = true;
#endif
  bool validated = false;
  bool started = false;
  StudyDescription description{
      "sweep",
      "A case file over a parameter grid, on all cores or MPI ranks; resumable.",
      [&](CLI::App& app) { AddFlags(app, flags); },
      [&](const StudyOptions& options) {
        Validate(options, flags, setup);
        validated = true;
      }};
  description.writes_output = writer;
  // The controller variants too: applied to every point.
  description.setting_groups = StudySettingGroupsWithControllerVariants();
  const int status = RunStudy(argc, argv, description, [&](const StudyOptions& options) {
    SweepRunOptions run;
    run.threads = flags.threads;
    run.checkpoint = setup.checkpoint;
    run.fingerprint = setup.fingerprint;
    run.progress = &std::cerr;
    const auto evaluate = [&](const SweepPoint& point) { return setup.sweep->Evaluate(point); };
    const std::size_t values = setup.sweep->columns().size();
    started = true;
#ifdef LOOKAHEAD_SWEEP_WITH_MPI
    if (session) {
      SweepResult result;
      try {
        result = RunSweepMpi(*session, *setup.grid, values, evaluate, run);
      } catch (const MpiSweepAborted& aborted) {
        return aborted.status();
      }
      PrintWorkers(session->rank(), result);
      if (session->rank() == 0) WriteOutputs(options, setup, result);
      return 0;
    }
#endif
    const SweepResult result = RunSweep(*setup.grid, values, evaluate, run);
    PrintWorkers(0, result);
    WriteOutputs(options, setup, result);
    return 0;
  });
#ifdef LOOKAHEAD_SWEEP_WITH_MPI
  // Rank 0 stopped after the common checks but before the sweep (e.g. --out in use): the
  // other ranks wait for its word.
  if (session && session->rank() == 0 && session->size() > 1 && validated && !started) {
    session->BroadcastStatus(status == 0 ? 1 : status);
  }
#endif
#ifndef LOOKAHEAD_SWEEP_WITH_MPI
  (void)validated;
  (void)started;
#endif
  if (status == 0 && writer) std::filesystem::remove(setup.checkpoint);
  return status;
}
