#include "lookahead/simulation/closed_loop_case_overrides.h"

#include "lookahead/simulation/closed_loop_case.h"

#include <stdexcept>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

// An adaptive scheme reads no step setting, a fixed-step one no tolerance, max_steps or
// sensitivity_error_control: the case's settings
// the new name does not read go with the old name.
void DropSettingsTheNameDoesNotRead(IntegratorConfig& config) {
  if (IntegratorReadsTolerances(config.name)) {
    config.step_size.reset();
    config.step_count.reset();
  } else {
    const IntegratorConfig defaults;
    config.rtol = defaults.rtol;
    config.atol = defaults.atol;
    config.max_steps = defaults.max_steps;
    config.sensitivity_error_control = defaults.sensitivity_error_control;
  }
}

// rtol and atol onto a scheme that reads them (RequireToleranceOverridesRead refuses them when
// no integrator of the run does).
void ApplyTolerances(IntegratorConfig& config, const CaseOverrides& overrides) {
  if (!IntegratorReadsTolerances(config.name)) return;
  if (overrides.rtol) config.rtol = *overrides.rtol;
  if (overrides.atol) config.atol = *overrides.atol;
}

}  // namespace

bool CaseOverrides::empty() const {
  return !loop_integrator && !lookahead_integrator && !dt && !lookahead_steps && !rtol && !atol &&
         !sensitivity && !preview && !T && !alpha;
}

IntegratorConfig ApplyLoopOverrides(IntegratorConfig config, const CaseOverrides& overrides) {
  if (overrides.loop_integrator) {
    config.name = *overrides.loop_integrator;
    DropSettingsTheNameDoesNotRead(config);
  }
  ApplyTolerances(config, overrides);
  return config;
}

IntegratorConfig ApplyLookaheadOverrides(IntegratorConfig config,
                                         const CaseOverrides& overrides) {
  if (overrides.lookahead_integrator) {
    config.name = *overrides.lookahead_integrator;
    DropSettingsTheNameDoesNotRead(config);
  }
  if (overrides.lookahead_steps) {
    config.step_count = *overrides.lookahead_steps;
    config.step_size.reset();
  }
  ApplyTolerances(config, overrides);
  return config;
}

std::vector<std::string> IntegratorsRunBy(const ClosedLoopCase& spec) {
  std::vector<std::string> names{spec.loop.name};
  if (spec.sensitivity != "analytic") names.push_back(spec.lookahead.name);
  return names;
}

void RequireToleranceOverridesRead(const CaseOverrides& overrides,
                                   const std::vector<std::string>& integrators) {
  if (!overrides.rtol && !overrides.atol) return;
  std::string list;
  for (const std::string& name : integrators) {
    if (IntegratorReadsTolerances(name)) return;
    list += (list.empty() ? "" : ", ") + name;
  }
  const std::string given = overrides.rtol ? "rtol = " + FormatNumber(*overrides.rtol)
                                           : "atol = " + FormatNumber(*overrides.atol);
  throw std::invalid_argument(given + ": every integrator of this run is fixed-step (" +
                              (list.empty() ? std::string("none") : list) +
                              ") and reads no tolerance; give an adaptive loop or lookahead "
                              "integrator with it, or drop it");
}

ClosedLoopCase ApplyCaseOverrides(ClosedLoopCase spec, const CaseOverrides& overrides) {
  spec.loop = ApplyLoopOverrides(spec.loop, overrides);
  if (overrides.dt) {
    if (spec.sample_period) {
      spec.sample_period = *overrides.dt;
    } else {
      spec.loop.step_size = *overrides.dt;
      spec.loop.step_count.reset();
    }
  }
  spec.lookahead = ApplyLookaheadOverrides(spec.lookahead, overrides);
  if (overrides.sensitivity) spec.sensitivity = *overrides.sensitivity;
  if (overrides.preview) spec.preview = ParseReferencePreview(*overrides.preview);
  if (overrides.T) spec.T = *overrides.T;
  if (overrides.alpha) spec.gain = GainSchedule(*overrides.alpha);
  return spec;
}

}  // namespace lookahead
