#include "lookahead/simulation/closed_loop_case_overrides.h"

#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {
namespace {

// An adaptive scheme reads no step setting: the case's fixed-step one goes with the old name.
void DropStepSettingsIfAdaptive(IntegratorConfig& config) {
  if (IsFixedStepIntegratorName(config.name)) return;
  config.step_size.reset();
  config.step_count.reset();
}

}  // namespace

bool CaseOverrides::empty() const {
  return !loop_integrator && !lookahead_integrator && !dt && !lookahead_steps && !rtol && !atol &&
         !sensitivity && !preview && !T && !alpha;
}

IntegratorConfig ApplyLoopOverrides(IntegratorConfig config, const CaseOverrides& overrides) {
  if (overrides.loop_integrator) {
    config.name = *overrides.loop_integrator;
    DropStepSettingsIfAdaptive(config);
  }
  if (overrides.rtol) config.rtol = *overrides.rtol;
  if (overrides.atol) config.atol = *overrides.atol;
  return config;
}

IntegratorConfig ApplyLookaheadOverrides(IntegratorConfig config,
                                         const CaseOverrides& overrides) {
  if (overrides.lookahead_integrator) {
    config.name = *overrides.lookahead_integrator;
    DropStepSettingsIfAdaptive(config);
  }
  if (overrides.lookahead_steps) {
    config.step_count = *overrides.lookahead_steps;
    config.step_size.reset();
  }
  if (overrides.rtol) config.rtol = *overrides.rtol;
  if (overrides.atol) config.atol = *overrides.atol;
  return config;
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
