#include "common/closed_loop_case.h"

#include <cctype>
#include <cstdio>

namespace lookahead {

ClosedLoopCase ApplyStudyOptions(ClosedLoopCase c, const StudyOptions& options) {
  c.loop = options.LoopIntegratorConfig(c.loop);
  if (options.dt) {
    if (c.sample_period) {
      c.sample_period = *options.dt;
    } else if (IsFixedStepIntegratorName(c.loop.name)) {
      c.loop.step_size = *options.dt;
      c.loop.step_count.reset();
    }
  }
  c.lookahead = options.LookaheadIntegratorConfig(c.lookahead);
  if (options.sensitivity) c.sensitivity = *options.sensitivity;
  if (options.preview) c.preview = ParseReferencePreview(*options.preview);
  if (options.T) c.T = *options.T;
  if (options.alpha) c.gain = GainSchedule(*options.alpha);
  return c;
}

std::string Slug(const std::string& label) {
  std::string slug;
  for (char ch : label) {
    if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-') {
      slug += ch;
    } else if (ch == ',' || ch == ';' || ch == '(' || ch == ')') {
      if (!slug.empty() && slug.back() != '_') slug += '_';
    }
  }
  while (!slug.empty() && slug.back() == '_') slug.pop_back();
  return slug.empty() ? "case" : slug;
}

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
