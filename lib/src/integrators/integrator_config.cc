#include "lookahead/integrators/integrator_config.h"

#include <algorithm>

#include "lookahead/core/validation.h"
#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/integrators/integrator_registry.h"

namespace lookahead {
namespace {

constexpr const char* kIntegratorConfigContext = "IntegratorConfig";

FixedStepSettings FixedStepFrom(const IntegratorConfig& config) {
  return FixedStepSettings{config.step_size, config.step_count};
}

}  // namespace

const std::vector<std::string>& IntegratorNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const IntegratorEntry& entry : IntegratorRegistry()) names.push_back(entry.name);
    return names;
  }();
  return kNames;
}

bool IsFixedStepIntegratorName(const std::string& name) {
  const IntegratorEntry* entry = FindIntegratorEntry(name);
  return entry && entry->fixed_step;
}

bool IntegratorReadsTolerances(const std::string& name) {
  const IntegratorEntry* entry = FindIntegratorEntry(name);
  return entry && !entry->fixed_step;
}

namespace {

// A fixed-step scheme reads none of the adaptive settings (rtol, atol, max_steps,
// sensitivity_error_control): one other than the default would be silently unused.
void RequireDefaultAdaptiveSettings(const IntegratorConfig& config) {
  const IntegratorConfig defaults;
  const auto refuse = [&](const char* field, const std::string& value) {
    ThrowInvalidArgument(kIntegratorConfigContext, field, value,
                         "unset for the fixed-step integrator " + config.name +
                             " (it reads step_size or step_count; " + field +
                             " applies to adaptive integrators)");
  };
  if (config.rtol != defaults.rtol) refuse("rtol", FormatNumber(config.rtol));
  if (config.atol != defaults.atol) refuse("atol", FormatNumber(config.atol));
  if (config.max_steps != defaults.max_steps) {
    refuse("max_steps", std::to_string(config.max_steps));
  }
  if (config.sensitivity_error_control != defaults.sensitivity_error_control) {
    refuse("sensitivity_error_control", config.sensitivity_error_control ? "true" : "false");
  }
}

}  // namespace

void ValidateIntegratorConfig(const IntegratorConfig& config) {
  IntegratorEntryOf(config.name);  // an unknown name is refused, listing the valid ones
  if (!IntegratorReadsTolerances(config.name)) {
    ValidateFixedStepSettings(FixedStepFrom(config));
    RequireDefaultAdaptiveSettings(config);
  } else {
    // An adaptive scheme chooses its own steps: a step setting would be silently ignored.
    if (config.step_size) {
      ThrowInvalidArgument(kIntegratorConfigContext, "step_size", FormatNumber(*config.step_size),
                           "unset for the adaptive integrator " + config.name +
                               " (it chooses its own steps; set rtol and atol)");
    }
    if (config.step_count) {
      ThrowInvalidArgument(kIntegratorConfigContext, "step_count",
                           std::to_string(*config.step_count),
                           "unset for the adaptive integrator " + config.name +
                               " (it chooses its own steps; set rtol and atol)");
    }
    RequirePositive(kIntegratorConfigContext, "rtol", config.rtol);
    RequirePositive(kIntegratorConfigContext, "atol", config.atol);
    if (config.max_steps < 1) {
      ThrowInvalidArgument(kIntegratorConfigContext, "max_steps", std::to_string(config.max_steps),
                           ">= 1");
    }
    if (config.name == "odeint-bulirsch-stoer" && !config.sensitivity_error_control) {
      ThrowInvalidArgument(kIntegratorConfigContext, "sensitivity_error_control", "false",
                           "true for odeint-bulirsch-stoer (its error checker is odeint's own, "
                           "over the whole augmented state)");
    }
  }
}

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorConfig& config) {
  ValidateIntegratorConfig(config);
  return IntegratorEntryOf(config.name).make(config);
}

}  // namespace lookahead
