#include "common/closed_loop_case.h"

#include <cstdio>
#include <stdexcept>
#include <utility>

#include "lookahead/core/validation.h"
#include "lookahead/io/file_name_slug.h"

namespace lookahead {

ClosedLoopCase ApplyStudyOptions(ClosedLoopCase c, const StudyOptions& options) {
  return ApplyControllerOptions(ApplyCaseOverrides(std::move(c), options.Overrides()), options);
}

ClosedLoopCase ApplyControllerOptions(ClosedLoopCase c, const StudyOptions& options) {
  if (options.law) c.law = ParseControlLaw(*options.law);
  if (options.newton) c.newton.method = ParseNewtonStepMethod(*options.newton);
  if (options.newton_damping) c.newton.damping = *options.newton_damping;
  if (options.newton_cutoff) c.newton.singular_value_cutoff = *options.newton_cutoff;
  if (options.input_limits) {
    // One entry for every input, else one per input (a count other than k is refused by the
    // case's validation, naming --input-limits).
    const std::vector<InputInterval> intervals = ParseInputLimitsText(*options.input_limits);
    const auto k = static_cast<Eigen::Index>(
        intervals.size() == 1 && c.plant ? c.plant->input_dimension() : intervals.size());
    c.input_limits.lower.resize(k);
    c.input_limits.upper.resize(k);
    for (Eigen::Index i = 0; i < k; ++i) {
      const InputInterval& interval = intervals[intervals.size() == 1 ? 0 : i];
      c.input_limits.lower(i) = interval.lower;
      c.input_limits.upper(i) = interval.upper;
    }
  }
  if (options.barrier_gamma) c.input_limits.gamma = *options.barrier_gamma;
  return c;
}

namespace {

// A shared flag and its key in StudyOptions::ToJson().
struct SharedFlag {
  const char* flag;
  const char* key;
};

// The shared flags that set each part of a case.
std::vector<SharedFlag> FlagsOf(ClosedLoopCasePart part) {
  const SharedFlag loop{"--loop-integrator", "loop_integrator"};
  const SharedFlag lookahead{"--lookahead-integrator", "lookahead_integrator"};
  const SharedFlag steps{"--lookahead-steps", "lookahead_steps"};
  const SharedFlag dt{"--dt", "dt"};
  const SharedFlag rtol{"--rtol", "rtol"};
  const SharedFlag atol{"--atol", "atol"};
  const SharedFlag T{"--T", "T"};
  switch (part) {
    case ClosedLoopCasePart::kCase: return {T};
    case ClosedLoopCasePart::kLoop: return {loop, dt, rtol, atol};
    case ClosedLoopCasePart::kLookahead: return {lookahead, steps, rtol, atol};
    case ClosedLoopCasePart::kPredictor:
      return {{"--sensitivity", "sensitivity"}, T, lookahead, steps};
    case ClosedLoopCasePart::kSimulation: return {dt, loop};
    case ClosedLoopCasePart::kController:
      return {{"--newton", "newton"},       {"--newton-damping", "newton_damping"},
              {"--newton-cutoff", "newton_cutoff"}, {"--input-limits", "input_limits"},
              {"--barrier-gamma", "barrier_gamma"}};
  }
  return {};
}

// "--sensitivity analytic --T 0.5": the flags of `part` the user gave, with their values.
std::string GivenFlags(ClosedLoopCasePart part, const StudyOptions& options) {
  const nlohmann::json given = options.ToJson();
  std::string text;
  for (const SharedFlag& flag : FlagsOf(part)) {
    const nlohmann::json& value = given.at(flag.key);
    if (value.is_null()) continue;
    if (!text.empty()) text += " ";
    text += std::string(flag.flag) + " " +
            (value.is_string()         ? value.get<std::string>()
             : value.is_number_float() ? FormatNumber(value.get<double>())  // "1e+12"
                                       : value.dump());
  }
  return text;
}

}  // namespace

void ValidateCasesForFlags(const std::vector<ClosedLoopCase>& cases, const StudyOptions& options) {
  for (const ClosedLoopCase& c : cases) {
    try {
      ValidateClosedLoopCase(c);
    } catch (const InvalidClosedLoopCase& error) {
      const std::string flags = GivenFlags(error.part(), options);
      throw std::invalid_argument("Invalid command line: " +
                                  (flags.empty() ? std::string("the study's case")
                                                 : flags) +
                                  " (case " + c.label + "): " + error.what());
    }
  }
}

void RequireToleranceFlagsUsed(const std::vector<ClosedLoopCase>& cases,
                               const StudyOptions& options) {
  std::vector<std::string> integrators;
  for (const ClosedLoopCase& c : cases) {
    for (std::string& name : IntegratorsRunBy(c)) integrators.push_back(std::move(name));
  }
  try {
    RequireToleranceOverridesRead(options.Overrides(), integrators);
  } catch (const std::invalid_argument& error) {
    const std::string flag = options.rtol ? "--rtol " + FormatNumber(*options.rtol)
                                          : "--atol " + FormatNumber(*options.atol);
    throw std::invalid_argument("Invalid command line: " + flag + ": " + error.what());
  }
}

void RequireBarrierGammaUsed(const std::vector<ClosedLoopCase>& cases,
                             const StudyOptions& options) {
  if (!options.barrier_gamma) return;
  for (const ClosedLoopCase& c : cases) {
    if (c.input_limits.active()) return;
  }
  throw std::invalid_argument("Invalid command line: --barrier-gamma " +
                              FormatNumber(*options.barrier_gamma) +
                              ": no case of this run has input limits (give --input-limits)");
}

void ValidateStudyCases(const std::vector<ClosedLoopCase>& cases, const StudyOptions& options) {
  ValidateCasesForFlags(cases, options);
  RequireToleranceFlagsUsed(cases, options);
  RequireBarrierGammaUsed(cases, options);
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
