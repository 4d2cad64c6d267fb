#include "common/closed_loop_case.h"

#include <cstdio>
#include <stdexcept>
#include <utility>

#include "lookahead/io/file_name_slug.h"

namespace lookahead {

ClosedLoopCase ApplyStudyOptions(ClosedLoopCase c, const StudyOptions& options) {
  return ApplyCaseOverrides(std::move(c), options.settings);
}

void ValidateCasesForFlags(const std::vector<ClosedLoopCase>& cases, const StudyOptions& options) {
  for (const ClosedLoopCase& c : cases) {
    try {
      ValidateClosedLoopCase(c);
    } catch (const InvalidClosedLoopCase& error) {
      const std::string flags = GivenSettingsFlags(options.settings);
      throw std::invalid_argument("Invalid command line: " +
                                  (flags.empty() ? std::string("the study's case") : flags) +
                                  " (case " + c.label + "): " + error.what());
    }
  }
}

void ValidateStudyCases(const std::vector<ClosedLoopCase>& cases, const StudyOptions& options) {
  try {
    RequireSettingsReadByRun(cases, options.settings.given());
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("Invalid command line: ") + error.what());
  }
  ValidateCasesForFlags(cases, options);
}

std::string Slug(const std::string& label) { return FileNameSlug(label); }

void PrintClosedLoopTable(const std::string& study, const std::vector<ClosedLoopCaseRun>& runs) {
  if (runs.empty()) return;
  std::printf("%s\n", study.c_str());
  std::printf("%-34s %12s %12s %12s %9s %12s %12s\n", "case", "E(window)", "mean|e|", "max|y|",
              "diverged", "peak|u|", "peak|u'|");
  for (const ClosedLoopCaseRun& run : runs) {
    const TrackingMetrics& m = run.metrics;
    std::printf("%-34s %12.4g %12.4g %12.4g %9s %12.4g %12.4g\n", run.spec.label.c_str(),
                m.error_integral, m.mean_abs_error, m.max_abs_output, m.diverged ? "yes" : "no",
                m.peak_abs_input, m.peak_abs_input_rate);
  }
  std::printf("(E over [%g, %g] s)\n", runs.front().metrics.error_window[0],
              runs.front().metrics.error_window[1]);
}

}  // namespace lookahead
