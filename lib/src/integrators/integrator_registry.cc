#include "lookahead/integrators/integrator_registry.h"

#include <stdexcept>

#include "lookahead/integrators/cvodes_integrator.h"
#include "lookahead/integrators/euler_integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/odeint_bulirsch_stoer_integrator.h"
#include "lookahead/integrators/odeint_dopri5_integrator.h"
#include "lookahead/integrators/odeint_fehlberg78_integrator.h"
#include "lookahead/integrators/odeint_runge_kutta4_integrator.h"
#include "lookahead/integrators/reference_mp_integrator.h"
#include "lookahead/integrators/runge_kutta4_integrator.h"

namespace lookahead {
namespace {

FixedStepSettings FixedStepSettingsOf(const IntegratorConfig& config) {
  return FixedStepSettings{config.step_size, config.step_count};
}

OdeintAdaptiveOptions OdeintOptionsOf(const IntegratorConfig& config) {
  return OdeintAdaptiveOptions{config.rtol, config.atol, config.max_steps,
                               config.sensitivity_error_control};
}

template <typename FixedStep>
std::unique_ptr<Integrator> MakeFixedStep(const IntegratorConfig& config) {
  return std::make_unique<FixedStep>(FixedStepSettingsOf(config));
}

template <typename Odeint>
std::unique_ptr<Integrator> MakeOdeint(const IntegratorConfig& config) {
  return std::make_unique<Odeint>(OdeintOptionsOf(config));
}

template <CvodesIntegrator::Method kMethod>
std::unique_ptr<Integrator> MakeCvodes(const IntegratorConfig& config) {
  CvodesIntegrator::Options options;
  options.method = kMethod;
  options.rtol = config.rtol;
  options.atol = config.atol;
  options.max_steps = config.max_steps;
  options.sensitivity_error_control = config.sensitivity_error_control;
  return std::make_unique<CvodesIntegrator>(options);
}

std::unique_ptr<Integrator> MakeReferenceMp(const IntegratorConfig& config) {
  ReferenceMpIntegrator::Options options;
  options.rtol = config.rtol;
  options.atol = config.atol;
  options.max_steps = config.max_steps;
  options.sensitivity_error_control = config.sensitivity_error_control;
  return std::make_unique<ReferenceMpIntegrator>(options);
}

IntegratorEntry FixedStep(std::string name, int order, int stages, LoopScheme scheme,
                          std::unique_ptr<Integrator> (*make)(const IntegratorConfig&)) {
  return {std::move(name), true, order, stages, scheme, true, false, make};
}

IntegratorEntry Adaptive(std::string name, int order,
                         std::unique_ptr<Integrator> (*make)(const IntegratorConfig&),
                         bool extended_precision = false) {
  return {std::move(name), false, order, 0, LoopScheme::kContinuous, true, extended_precision,
          make};
}

std::string RegistryNameList() {
  std::string joined;
  for (const IntegratorEntry& entry : IntegratorRegistry()) {
    joined += (joined.empty() ? "" : ", ") + entry.name;
  }
  return joined;
}

}  // namespace

const std::vector<IntegratorEntry>& IntegratorRegistry() {
  using Method = CvodesIntegrator::Method;
  static const std::vector<IntegratorEntry> kRegistry = {
      FixedStep("euler", 1, 1, LoopScheme::kEuler, MakeFixedStep<EulerIntegrator>),
      FixedStep("rk4", 4, 4, LoopScheme::kRungeKutta4, MakeFixedStep<RungeKutta4Integrator>),
      Adaptive("cvodes-bdf", 5, MakeCvodes<Method::kBdf>),  // variable order 1-5
      Adaptive("cvodes-adams", 12, MakeCvodes<Method::kAdams>),  // variable order 1-12
      FixedStep("odeint-rk4", 4, 4, LoopScheme::kRungeKutta4,
                MakeFixedStep<OdeintRungeKutta4Integrator>),
      Adaptive("odeint-dopri5", 5, MakeOdeint<OdeintDopri5Integrator>),
      Adaptive("odeint-rk78", 8, MakeOdeint<OdeintFehlberg78Integrator>),
      Adaptive("odeint-bulirsch-stoer", 0, MakeOdeint<OdeintBulirschStoerIntegrator>),
      Adaptive("reference-mp", 8, MakeReferenceMp, /*extended_precision=*/true),
  };
  return kRegistry;
}

const IntegratorEntry* FindIntegratorEntry(const std::string& name) {
  for (const IntegratorEntry& entry : IntegratorRegistry()) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

const IntegratorEntry& IntegratorEntryOf(const std::string& name) {
  if (const IntegratorEntry* entry = FindIntegratorEntry(name)) return *entry;
  throw std::invalid_argument("Invalid IntegratorConfig: name = \"" + name +
                              "\"; must be one of " + RegistryNameList());
}

std::string LoopSchemeName(LoopScheme scheme) {
  switch (scheme) {
    case LoopScheme::kContinuous: return "continuous";
    case LoopScheme::kEuler: return "euler";
    case LoopScheme::kRungeKutta4: return "rk4";
  }
  return "unknown";
}

}  // namespace lookahead
