#include "lookahead/integrators/integrator_config.h"

#include <algorithm>

#include "lookahead/core/validation.h"
#include "lookahead/integrators/cvodes_integrator.h"
#include "lookahead/integrators/euler_integrator.h"
#include "lookahead/integrators/odeint_bulirsch_stoer_integrator.h"
#include "lookahead/integrators/odeint_dopri5_integrator.h"
#include "lookahead/integrators/odeint_fehlberg78_integrator.h"
#include "lookahead/integrators/odeint_runge_kutta4_integrator.h"
#include "lookahead/integrators/reference_mp_integrator.h"
#include "lookahead/integrators/runge_kutta4_integrator.h"

namespace lookahead {
namespace {

constexpr const char* kIntegratorConfigContext = "IntegratorConfig";

std::string JoinNames() {
  std::string joined;
  for (const std::string& name : IntegratorNames()) {
    if (!joined.empty()) joined += ", ";
    joined += name;
  }
  return joined;
}

FixedStepSettings FixedStepFrom(const IntegratorConfig& config) {
  return FixedStepSettings{config.step_size, config.step_count};
}

OdeintAdaptiveOptions OdeintOptionsFrom(const IntegratorConfig& config) {
  return OdeintAdaptiveOptions{config.rtol, config.atol, config.max_steps,
                               config.sensitivity_error_control};
}

// The adaptive schemes of Boost.Odeint in double and reference-mp, or nullptr.
std::unique_ptr<Integrator> MakeOdeintAdaptive(const IntegratorConfig& config) {
  if (config.name == "odeint-dopri5") {
    return std::make_unique<OdeintDopri5Integrator>(OdeintOptionsFrom(config));
  }
  if (config.name == "odeint-rk78") {
    return std::make_unique<OdeintFehlberg78Integrator>(OdeintOptionsFrom(config));
  }
  if (config.name == "odeint-bulirsch-stoer") {
    return std::make_unique<OdeintBulirschStoerIntegrator>(OdeintOptionsFrom(config));
  }
  if (config.name == "reference-mp") {
    ReferenceMpIntegrator::Options options;
    options.rtol = config.rtol;
    options.atol = config.atol;
    options.max_steps = config.max_steps;
    options.sensitivity_error_control = config.sensitivity_error_control;
    return std::make_unique<ReferenceMpIntegrator>(options);
  }
  return nullptr;
}

}  // namespace

const std::vector<std::string>& IntegratorNames() {
  static const std::vector<std::string> kNames = {
      "euler",         "rk4",         "cvodes-bdf",           "cvodes-adams", "odeint-rk4",
      "odeint-dopri5", "odeint-rk78", "odeint-bulirsch-stoer", "reference-mp"};
  return kNames;
}

bool IsFixedStepIntegratorName(const std::string& name) {
  return name == "euler" || name == "rk4" || name == "odeint-rk4";
}

void ValidateIntegratorConfig(const IntegratorConfig& config) {
  const auto& names = IntegratorNames();
  if (std::find(names.begin(), names.end(), config.name) == names.end()) {
    ThrowInvalidArgument(kIntegratorConfigContext, "name", "\"" + config.name + "\"",
                         "one of " + JoinNames());
  }
  if (IsFixedStepIntegratorName(config.name)) {
    ValidateFixedStepSettings(FixedStepFrom(config));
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
  if (config.name == "euler") return std::make_unique<EulerIntegrator>(FixedStepFrom(config));
  if (config.name == "rk4") return std::make_unique<RungeKutta4Integrator>(FixedStepFrom(config));
  if (config.name == "odeint-rk4") {
    return std::make_unique<OdeintRungeKutta4Integrator>(FixedStepFrom(config));
  }
  if (std::unique_ptr<Integrator> odeint = MakeOdeintAdaptive(config)) return odeint;
  CvodesIntegrator::Options options;
  options.method = config.name == "cvodes-bdf" ? CvodesIntegrator::Method::kBdf
                                               : CvodesIntegrator::Method::kAdams;
  options.rtol = config.rtol;
  options.atol = config.atol;
  options.max_steps = config.max_steps;
  options.sensitivity_error_control = config.sensitivity_error_control;
  return std::make_unique<CvodesIntegrator>(options);
}

}  // namespace lookahead
