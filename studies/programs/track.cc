// track CASE.toml: does the case's closed loop track its target, and how well.
//
// Runs the tracking case of a case file (plant, reference, controller, loop and lookahead
// integrators, simulation; the shared flags override the file) and reports the metrics: the
// error integral over [analysis] error_window, mean and max |r - y| there, peak |u| and |u'|,
// divergence with its time and reason. A memoryless plant y = g(u) runs the flow
// u' = alpha (dg/du)^{-1} (r - g(u)) instead (RunMemorylessFlow); a case of controller.kind =
// "nmpc" runs the NMPC baseline (RunNmpcCase, built with lookahead::nmpc) and reports its
// compute per control step as well.
// Run:    track CASE.toml [--out DIR] [--T T] [--alpha A] [--loop-integrator NAME] [--dt DT]
//         [--lookahead-integrator NAME] [--lookahead-steps N] [--rtol R] [--atol A]
//         [--sensitivity NAME] [--preview t+T|t] [--law paper|feedforward]
//         [--newton lu|damped|pinv] [--newton-damping L] [--newton-cutoff C]
//         [--input-limits U|LO:HI[,...]] [--barrier-gamma G]
// Writes: DIR/summary.json (the case file, the overrides, the case's params and metrics),
//         DIR/<label>.csv (t, x, u, y, r, error, u'), DIR/track_output.{png,svg} (y and r),
//         DIR/track_error.{png,svg} (|r - y| on a log axis), DIR/track_input.{png,svg} (u),
//         DIR/track_input_rate.{png,svg} (u'); a table on stdout. With [analysis]
//         lyapunov_window = [a, b]: the loop's finite-time Lyapunov exponents over it
//         (ComputeTrackingLyapunovExponents), printed and as summary.json lyapunov_exponents.
//         With [analysis] floquet = "loop" or "continuous": the Floquet multipliers of that loop
//         along the periodic reference (ComputeFloquetMultipliers), printed and as
//         summary.json floquet_multipliers.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "programs/common/case_program.h"
#include "common/closed_loop_case.h"
#include "common/closed_loop_study.h"
#include "programs/common/figure_outputs.h"
#include "common/study_options.h"
#include "lookahead/analysis/floquet_multipliers.h"
#include "lookahead/analysis/tracking_linearization.h"
#include "lookahead/analysis/tracking_lyapunov.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/simulation/memoryless_experiment.h"
#ifdef LOOKAHEAD_TRACK_WITH_NMPC
#include "lookahead/nmpc/nmpc_case.h"
#endif

namespace {

using namespace lookahead;

// max |r - y| over the samples inside the error window (NaN when none or diverged before).
double MaxErrorInWindow(const std::vector<double>& time, const Matrix& r, const Matrix& y,
                        const std::array<double, 2>& window) {
  double max_error = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] < window[0] || time[i] > window[1]) continue;
    const Eigen::Index row = static_cast<Eigen::Index>(i);
    const double error = (r.row(row) - y.row(row)).norm();
    max_error = std::isnan(max_error) ? error : std::max(max_error, error);
  }
  return max_error;
}

// One series per column of `values` against `time`, labelled stem1, stem2, ...
std::vector<Series> ColumnSeries(const std::vector<double>& time, const Matrix& values,
                                 const std::string& stem, const std::string& style = "lines") {
  std::vector<Series> series;
  for (Eigen::Index j = 0; j < values.cols(); ++j) {
    Series s;
    s.label = stem + std::to_string(j + 1);
    s.x = time;
    s.y.assign(values.col(j).data(), values.col(j).data() + values.rows());
    s.style = style;
    series.push_back(s);
  }
  return series;
}

Figure LineFigure(const std::string& title, const std::string& y_label, std::vector<Series> s) {
  Figure figure;
  figure.title = title;
  figure.x_label = "time t (s)";
  figure.y_label = y_label;
  figure.series = std::move(s);
  figure.legend = LegendPosition::kBelow;
  figure.vary_dash_types = false;
  return figure;
}

// The figures of a run: y and r, |r - y| (log), u, u'.
void RenderTrackFigures(const std::string& label, const std::vector<double>& time,
                        const Matrix& y, const Matrix& r, const Matrix& u, const Matrix& rate,
                        const Figure& error, FigureOutputs& figures) {
  std::vector<Series> outputs = ColumnSeries(time, r, "target r", "dashed");
  for (Series& s : ColumnSeries(time, y, "output y")) outputs.push_back(s);
  figures.Render(LineFigure(label + ": output y and target r", "y, r", outputs), "track_output");
  figures.Render(error, "track_error", WideFigureOptions());
  figures.Render(LineFigure(label + ": input u", "u", ColumnSeries(time, u, "u")), "track_input");
  figures.Render(LineFigure(label + ": input rate u'", "u'", ColumnSeries(time, rate, "u'")),
                 "track_input_rate");
}

// The summary's outputs: the figures drawn, the CSV files, and the figures not drawn.
void AddOutputs(JsonSummary& summary, const FigureOutputs& figures,
                const std::vector<std::string>& csv) {
  summary.root()["outputs"] = OutputFilesJson(figures.drawn(), csv);
  summary.root()["figures_not_drawn"] = figures.NotDrawnJson();
}

// [analysis] lyapunov_window: the finite-time Lyapunov exponents of the loop over it, printed
// and in the summary's lyapunov_exponents.
void AddLyapunovExponents(const StudyOptions& options, const CaseFile& file,
                          JsonSummary& summary) {
  if (!file.analysis.lyapunov_window) return;
  const std::array<double, 2>& window = *file.analysis.lyapunov_window;
  const TrackingLyapunovExponents lyapunov =
      ComputeTrackingLyapunovExponents(file.closed_loop, window);
  summary.root()["lyapunov_exponents"] = {
      {"exponents", VectorToJson(lyapunov.exponents)},
      {"requested_window", {window[0], window[1]}},
      {"window", {lyapunov.window_start, lyapunov.window_end}},
      {"steps", lyapunov.steps},
      {"step", lyapunov.step},
      {"sampled", file.closed_loop.simulation.sample_period.has_value()},
      {"diverged", lyapunov.diverged},
      {"exact_second_derivatives", lyapunov.exact_second_derivatives}};
  std::printf("%s: Lyapunov exponents over [%g, %g] (%lld steps of %g s)%s:", options.study.c_str(),
              lyapunov.window_start, lyapunov.window_end, lyapunov.steps, lyapunov.step,
              lyapunov.diverged ? ", diverged before the end" : "");
  for (Eigen::Index i = 0; i < lyapunov.exponents.size(); ++i) {
    std::printf(" %.6g", lyapunov.exponents[i]);
  }
  std::printf(" 1/s\n");
}

// The window's case must have a step map with a linearisation: refused before anything runs.
void ValidateLyapunovWindow(const CaseFile& file) {
  if (!file.analysis.lyapunov_window) return;
  if (file.is_nmpc()) {
    file.Fail("analysis.lyapunov_window", "the NMPC loop has no linearisation here; remove the "
                                          "key");
  }
  const ClosedLoopCase& c = file.closed_loop;
  if (!c.simulation.sample_period && !IsFixedStepIntegratorName(c.simulation.loop.name)) {
    file.Fail("analysis.lyapunov_window",
              "needs a step map: loop.name = \"" + c.simulation.loop.name +
                  "\" is adaptive (use euler, rk4 or odeint-rk4, or a sampled-data loop)");
  }
  try {
    const TrackingLinearization linearization(c);
  } catch (const std::invalid_argument& error) {
    file.Fail("analysis.lyapunov_window", std::string("the loop has no linearisation: ") +
                                              error.what());
  }
}

// The options of [analysis] floquet ("loop" or "continuous").
FloquetOptions FloquetOptionsOf(const CaseFile& file) {
  FloquetOptions floquet;
  floquet.loop = *file.analysis.floquet == "continuous" ? FloquetLoop::kContinuous
                                                        : FloquetLoop::kCaseLoop;
  return floquet;
}

// [analysis] floquet: the periodic orbit and its multipliers, printed and in the summary's
// floquet_multipliers.
void AddFloquetMultipliers(const StudyOptions& options, const CaseFile& file,
                           JsonSummary& summary) {
  if (!file.analysis.floquet) return;
  const FloquetMultipliers f = ComputeFloquetMultipliers(file.closed_loop, FloquetOptionsOf(file));
  summary.root()["floquet_multipliers"] = {
      {"requested_loop", *file.analysis.floquet},
      {"loop", f.loop},
      {"period", f.period},
      {"steps_per_period", f.steps_per_period},
      {"step", f.step},
      {"settled", f.settled},
      {"orbit_found", f.orbit_found},
      {"iterations", f.iterations},
      {"residual", f.residual},
      {"moduli", VectorToJson(f.moduli)},
      {"real", VectorToJson(f.multipliers.real())},
      {"imag", VectorToJson(f.multipliers.imag())},
      {"orbit_state", VectorToJson(f.orbit_state)},
      {"exact_second_derivatives", f.exact_second_derivatives}};
  std::printf("%s: Floquet multipliers of the %s loop, period %g s: orbit %s (%d Newton updates, "
              "residual %.3g); moduli",
              options.study.c_str(), f.loop.c_str(), f.period,
              f.orbit_found ? "found" : "not found", f.iterations, f.residual);
  for (Eigen::Index i = 0; i < f.moduli.size(); ++i) std::printf(" %.6g", f.moduli[i]);
  std::printf("\n");
}

// [analysis] floquet's refusals (no period, P not a whole number of steps, ...) before
// anything runs.
void ValidateFloquet(const CaseFile& file) {
  if (!file.analysis.floquet) return;
  if (file.is_nmpc()) {
    file.Fail("analysis.floquet", "the NMPC loop has no linearisation here; remove the key");
  }
  try {
    CheckFloquetCase(file.closed_loop, FloquetOptionsOf(file));
  } catch (const std::invalid_argument& error) {
    file.Fail("analysis.floquet", error.what());
  }
}

int RunClosedLoop(const StudyOptions& options, const CaseProgram& program) {
  const ClosedLoopCaseRun run = RunCases(options.study, {program.file().closed_loop}).front();
  JsonSummary summary(options.study, options.command_line);
  program.Describe(summary, options);
  AddLyapunovExponents(options, program.file(), summary);
  AddFloquetMultipliers(options, program.file(), summary);
  nlohmann::json json = ClosedLoopCaseToJson(run);
  const SimulationResult& r = run.result;
  json["metrics"]["max_abs_error"] =
      MaxErrorInWindow(r.time, r.references, r.outputs, run.metrics.error_window);
  summary.AddCase(json);
  PrintClosedLoopTable(options.study, {run});
  const std::vector<std::string> csv = WriteCaseCsvFiles({run}, options.out);
  FigureOutputs figures(options.study, options.out);
  RenderTrackFigures(run.spec.label, r.time, r.outputs, r.references, r.inputs, r.input_rates,
                     TrackingErrorFigure(run.spec.label + ": tracking error", {run}), figures);
  AddOutputs(summary, figures, csv);
  summary.Write(options.out / "summary.json");
  return 0;
}

#ifdef LOOKAHEAD_TRACK_WITH_NMPC
// controller.kind = "nmpc": the NMPC in the sampled-data loop (RunNmpcCase), its metrics and
// compute per step, the same CSV and figures (u' is NaN: the NMPC has no input rate).
int RunNmpc(const StudyOptions& options, const CaseProgram& program) {
  const CaseFile& file = program.file();
  const NmpcCaseRun nmpc = RunNmpcCase(file.closed_loop, file.nmpc);
  const ClosedLoopCaseRun run = AsClosedLoopCaseRun(nmpc);
  JsonSummary summary(options.study, options.command_line);
  program.Describe(summary, options);
  nlohmann::json json = NmpcCaseRunToJson(nmpc);
  const SimulationResult& r = run.result;
  json["metrics"]["max_abs_error"] =
      MaxErrorInWindow(r.time, r.references, r.outputs, run.metrics.error_window);
  summary.AddCase(json);
  const NmpcComputeStatistics& compute = nmpc.run.compute;
  std::printf("%s: %s (nmpc, N = %d), error integral %.6g over [%g, %g], peak |u| %.6g, "
              "CPU per step median %.0f us, p99 %.0f us, max %.0f us, %.2f IPOPT iterations "
              "per step, %d failures of %d solves%s\n",
              options.study.c_str(), run.spec.label.c_str(), file.nmpc.horizon_steps,
              run.metrics.error_integral, run.metrics.error_window[0],
              run.metrics.error_window[1], run.metrics.peak_abs_input, compute.median_cpu_us,
              compute.p99_cpu_us, compute.max_cpu_us, compute.mean_iterations, compute.failures,
              compute.solves, run.metrics.diverged ? ", diverged" : "");
  const std::vector<std::string> csv = WriteCaseCsvFiles({run}, options.out);
  FigureOutputs figures(options.study, options.out);
  RenderTrackFigures(run.spec.label, r.time, r.outputs, r.references, r.inputs, r.input_rates,
                     TrackingErrorFigure(run.spec.label + ": tracking error", {run}), figures);
  AddOutputs(summary, figures, csv);
  summary.Write(options.out / "summary.json");
  return 0;
}
#endif

// The memoryless flow's metrics and CSV (t, u.., y.., r.., error, udot..).
nlohmann::json MemorylessJson(const CaseFile& file, const MemorylessFlowRun& run) {
  const ClosedLoopCase& c = file.closed_loop;
  return {{"label", c.label},
          {"params",
           {{"plant", file.memoryless_plant->name()},
            {"reference", c.reference->Describe()},
            {"alpha", c.controller.gain.final_alpha()},
            {"loop_integrator", c.simulation.loop.name},
            {"t_final", c.simulation.t_final}}},
          {"metrics",
           {{"limsup_error", run.limsup_error},
            {"mean_abs_error", run.mean_abs_error},
            {"max_abs_error", MaxErrorInWindow(run.time, run.references, run.outputs,
                                               ErrorWindowOf(c))},
            {"error_window", {run.window_start, c.simulation.t_final}},
            {"max_abs_output", run.max_abs_output},
            {"final_output", VectorToJson(run.final_output)},
            {"peak_abs_input", run.peak_abs_input},
            {"peak_abs_input_rate", run.peak_abs_input_rate},
            {"diverged", run.diverged},
            {"status", RunStatusName(run.status)},
            {"divergence_time", run.divergence_time},
            {"divergence_reason", run.divergence_reason}}}};
}

void WriteMemorylessCsv(const MemorylessFlowRun& run, const std::filesystem::path& path) {
  std::vector<std::string> header{"t"};
  const Eigen::Index k = run.inputs.cols();
  for (const char* stem : {"u", "y", "r"}) {
    for (Eigen::Index j = 0; j < k; ++j) header.push_back(stem + std::to_string(j + 1));
  }
  header.push_back("error");
  for (Eigen::Index j = 0; j < k; ++j) header.push_back("udot" + std::to_string(j + 1));
  CsvTable table(header);
  for (std::size_t i = 0; i < run.time.size(); ++i) {
    const Eigen::Index row = static_cast<Eigen::Index>(i);
    std::vector<double> values{run.time[i]};
    for (const Matrix* m : {&run.inputs, &run.outputs, &run.references}) {
      for (Eigen::Index j = 0; j < k; ++j) values.push_back((*m)(row, j));
    }
    values.push_back(run.error[i]);
    for (Eigen::Index j = 0; j < k; ++j) values.push_back(run.rates(row, j));
    table.AddRow(values);
  }
  table.WriteCsv(path);
}

int RunMemoryless(const StudyOptions& options, const CaseProgram& program) {
  const CaseFile& file = program.file();
  const MemorylessFlowRun run = RunMemorylessFlow(*file.memoryless_plant, *file.closed_loop.reference,
                                                  CaseMemorylessFlowSettings(file));
  JsonSummary summary(options.study, options.command_line);
  program.Describe(summary, options);
  summary.AddCase(MemorylessJson(file, run));
  std::printf("%s: %s, limsup |r - y| %.6g, mean |r - y| %.6g over [%g, %g]%s\n",
              options.study.c_str(), file.closed_loop.label.c_str(), run.limsup_error,
              run.mean_abs_error, run.window_start, file.closed_loop.simulation.t_final,
              run.diverged ? ", diverged" : "");
  const std::string csv = Slug(file.closed_loop.label) + ".csv";
  WriteMemorylessCsv(run, options.out / csv);
  Series error_series;
  error_series.label = "|r - y|";
  error_series.x = run.time;
  error_series.y = run.error;
  Figure error = LineFigure(file.closed_loop.label + ": tracking error",
                            "|r(t) - y(t)| (log scale)", {error_series});
  error.log_y = true;
  for (double& e : error.series.front().y) e = e > 1e-12 ? e : std::nan("");
  FigureOutputs figures(options.study, options.out);
  RenderTrackFigures(file.closed_loop.label, run.time, run.outputs, run.references, run.inputs,
                     run.rates, error, figures);
  AddOutputs(summary, figures, {csv});
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CaseProgram program({{"--quick", "track runs the case as its file gives it (shorten "
                                   "[simulation] t_final instead)"},
                       {"--seed", "nothing in track is random"}});
  program.AcceptNmpcCases();
  return RunStudy(
      argc, argv,
      program.Description(
          "track",
          "track CASE.toml: the closed loop of a case file, its metrics (error "
          "integral over the window, mean and max error, peak |u| and |u'|, divergence) and "
          "figures of y against r, the error on a log axis, u and u'. Shared flags override the "
          "file, the controller variants' flags (--law, --newton, --input-limits, ...) its "
          "[controller] keys.",
          [&](const StudyOptions& options) {
            program.Load(options);
            if (!program.file().memoryless_plant) {
              ValidateLyapunovWindow(program.file());
              ValidateFloquet(program.file());
            }
#ifndef LOOKAHEAD_TRACK_WITH_NMPC
            if (program.file().is_nmpc()) {
              program.file().Fail("controller.kind",
                                  "\"nmpc\": this build has no lookahead::nmpc (IPOPT was not "
                                  "found: install coinor-libipopt-dev and rebuild)");
            }
#endif
          }),
      [&](const StudyOptions& options) {
#ifdef LOOKAHEAD_TRACK_WITH_NMPC
        if (program.file().is_nmpc()) return RunNmpc(options, program);
#endif
        return program.file().memoryless_plant ? RunMemoryless(options, program)
                                               : RunClosedLoop(options, program);
      });
}
