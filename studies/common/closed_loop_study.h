#pragma once
/// @file
/// What the closed-loop studies (position_ramp, position_sine, pendulum_constant,
/// pendulum_sine) share beyond one case: choosing the cases from the flags, running them with
/// progress on stderr, writing their CSV files, and turning runs into figure series.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/closed_loop_case.h"
#include "common/study_options.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/reporting/closed_loop_case_report.h"

namespace lookahead {

/// "T = 0.15, alpha = 20" (", alpha = ..." left out for alpha = 1), the label of a paper case.
std::string CaseLabel(double T, double alpha);

/// The cases a study runs: each paper case with ApplyStudyOptions, or, when --T or --alpha is
/// given, one case (the first paper case with the overrides) relabelled with its T and alpha
/// (--T, --alpha run one case instead of the paper's set).
std::vector<ClosedLoopCase> ResolveCases(const std::vector<ClosedLoopCase>& paper_cases,
                                         const StudyOptions& options);

/// Runs every case in order with a ProgressReporter on stderr ("[<study>] cases i/n").
std::vector<ClosedLoopCaseRun> RunCases(const std::string& study,
                                        const std::vector<ClosedLoopCase>& cases);

/// Writes <out>/<Slug(label)>.csv for every run (WriteClosedLoopCaseCsv) and returns the file
/// names, in the order of the runs.
std::vector<std::string> WriteCaseCsvFiles(const std::vector<ClosedLoopCaseRun>& runs,
                                           const std::filesystem::path& out);

/// The recorded output y_component(t) of a run as a figure series labelled `label`.
Series OutputSeries(const ClosedLoopCaseRun& run, const std::string& label, int component = 0);
/// The reference r_component(t) of a run (the value at t, not the preview).
Series ReferenceSeries(const ClosedLoopCaseRun& run, const std::string& label,
                       int component = 0);
/// |y_component(t)| with non-positive values as NaN, for a log-magnitude view.
Series AbsoluteOutputSeries(const ClosedLoopCaseRun& run, const std::string& label,
                            int component = 0);
/// The tracking error |r(t) - y(t)| (Euclidean norm), values <= floor as NaN so that a log axis
/// shows only resolved errors.
Series TrackingErrorSeries(const ClosedLoopCaseRun& run, const std::string& label,
                           double floor = 0.0);
/// The input rate u'_component(t).
Series InputRateSeries(const ClosedLoopCaseRun& run, const std::string& label,
                       int component = 0);

/// The tracking-error-over-time figure of a study: |r - y| of every run on a log axis, the
/// legend to the right (render it with WideFigureOptions()). Values at or below 1e-12 (the
/// round-off level of these runs' outputs) are left out; when that leaves nothing (every error
/// at or below it), the figure's empty note says so.
Figure TrackingErrorFigure(const std::string& title, const std::vector<ClosedLoopCaseRun>& runs);

/// 1400 x 650: room for a legend of long case labels beside the plot.
RenderOptions WideFigureOptions();

/// The summary's "figures" and "csv" lists as a JSON object, for readers such as run_all.
nlohmann::json OutputFilesJson(const std::vector<std::string>& figure_stems,
                               const std::vector<std::string>& csv_files);

}  // namespace lookahead
