#include "common/closed_loop_study.h"

#include <cmath>
#include <limits>

#include "common/progress_reporter.h"
#include "lookahead/core/validation.h"
#include "lookahead/reporting/closed_loop_case_report.h"

namespace lookahead {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Series ColumnSeries(const ClosedLoopCaseRun& run, const Matrix& values, int component,
                    const std::string& label) {
  Series series;
  series.label = label;
  series.x = run.result.time;
  series.y.resize(run.result.sample_count());
  for (std::size_t i = 0; i < series.y.size(); ++i) {
    series.y[i] = values(static_cast<Eigen::Index>(i), component);
  }
  return series;
}

}  // namespace

std::string CaseLabel(double T, double alpha) {
  std::string label = "T = " + FormatNumber(T);
  if (alpha != 1.0) label += ", alpha = " + FormatNumber(alpha);
  return label;
}

std::vector<ClosedLoopCase> ResolveCases(const std::vector<ClosedLoopCase>& paper_cases,
                                         const StudyOptions& options) {
  if (!options.Has("T") && !options.Has("alpha")) {
    std::vector<ClosedLoopCase> cases;
    for (const ClosedLoopCase& c : paper_cases) cases.push_back(ApplyStudyOptions(c, options));
    return cases;
  }
  ClosedLoopCase single = ApplyStudyOptions(paper_cases.front(), options);
  single.label = CaseLabel(single.predictor.horizon, single.controller.gain.final_alpha());
  return {single};
}

std::vector<ClosedLoopCaseRun> RunCases(const std::string& study,
                                        const std::vector<ClosedLoopCase>& cases) {
  std::vector<ClosedLoopCaseRun> runs;
  ProgressReporter progress(study, "cases", static_cast<long long>(cases.size()));
  progress.Update(0);  // shown before the first case, which may take long
  for (const ClosedLoopCase& c : cases) {
    runs.push_back(RunClosedLoopCase(c));
    progress.Advance();
  }
  progress.Finish();
  return runs;
}

std::vector<std::string> WriteCaseCsvFiles(const std::vector<ClosedLoopCaseRun>& runs,
                                           const std::filesystem::path& out) {
  std::vector<std::string> names;
  for (const ClosedLoopCaseRun& run : runs) {
    names.push_back(Slug(run.spec.label) + ".csv");
    WriteClosedLoopCaseCsv(run, out / names.back());
  }
  return names;
}

Series OutputSeries(const ClosedLoopCaseRun& run, const std::string& label, int component) {
  return ColumnSeries(run, run.result.outputs, component, label);
}

Series ReferenceSeries(const ClosedLoopCaseRun& run, const std::string& label, int component) {
  return ColumnSeries(run, run.result.references, component, label);
}

Series AbsoluteOutputSeries(const ClosedLoopCaseRun& run, const std::string& label,
                            int component) {
  Series series = ColumnSeries(run, run.result.outputs, component, label);
  for (double& value : series.y) value = std::abs(value) > 0.0 ? std::abs(value) : kNaN;
  return series;
}

Series TrackingErrorSeries(const ClosedLoopCaseRun& run, const std::string& label,
                           double floor) {
  Series series;
  series.label = label;
  series.x = run.result.time;
  series.y.resize(run.result.sample_count());
  for (std::size_t i = 0; i < series.y.size(); ++i) {
    const Eigen::Index row = static_cast<Eigen::Index>(i);
    const double error = (run.result.references.row(row) - run.result.outputs.row(row)).norm();
    series.y[i] = error > floor ? error : kNaN;
  }
  return series;
}

Series InputRateSeries(const ClosedLoopCaseRun& run, const std::string& label, int component) {
  return ColumnSeries(run, run.result.input_rates, component, label);
}

Figure TrackingErrorFigure(const std::string& title, const std::vector<ClosedLoopCaseRun>& runs) {
  Figure figure;
  figure.title = title;
  figure.x_label = "time t (s)";
  figure.y_label = "tracking error |r(t) - y(t)| (log scale)";
  figure.log_y = true;
  // Errors below 1e-12 are round-off of outputs of order 1 and would stretch the log axis.
  constexpr double kRoundOffFloor = 1e-12;
  bool all_at_round_off = true;  // every error finite and at or below the floor
  for (const ClosedLoopCaseRun& run : runs) {
    figure.series.push_back(TrackingErrorSeries(run, run.spec.label, kRoundOffFloor));
    for (Eigen::Index i = 0; i < run.result.outputs.rows(); ++i) {
      const double error = (run.result.references.row(i) - run.result.outputs.row(i)).norm();
      if (!(error <= kRoundOffFloor)) all_at_round_off = false;
    }
  }
  if (all_at_round_off) {
    figure.empty_note = "every error |r - y| is at or below 1e-12 (rounding level): the loop "
                        "tracks exactly, nothing to draw on a log axis";
  }
  figure.legend = LegendPosition::kOutsideRight;
  return figure;
}

RenderOptions WideFigureOptions() {
  RenderOptions options;
  options.width = 1400;
  options.height = 650;
  return options;
}

nlohmann::json OutputFilesJson(const std::vector<std::string>& figure_stems,
                               const std::vector<std::string>& csv_files) {
  nlohmann::json figures = nlohmann::json::array();
  for (const std::string& stem : figure_stems) {
    figures.push_back({{"png", stem + ".png"}, {"svg", stem + ".svg"}});
  }
  return {{"figures", figures}, {"csv", csv_files}};
}

}  // namespace lookahead
