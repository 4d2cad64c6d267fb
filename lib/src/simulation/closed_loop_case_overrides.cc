#include "lookahead/simulation/closed_loop_case_overrides.h"

#include <stdexcept>

#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

void CaseOverrides::Set(const std::string& name, SettingValue value, std::string origin) {
  const CaseSetting* setting = FindCaseSetting(name);
  if (setting == nullptr) {
    throw std::invalid_argument("Invalid overrides: unknown setting \"" + name + "\"");
  }
  GivenSetting given{setting, CheckSettingValue(*setting, std::move(value)), std::move(origin), 1};
  for (GivenSetting& g : given_) {
    if (g.setting == setting) {
      g = std::move(given);
      return;
    }
  }
  given_.push_back(std::move(given));
}

const SettingValue* CaseOverrides::Find(const std::string& name) const {
  for (const GivenSetting& g : given_) {
    if (g.setting->name == name) return &g.value;
  }
  return nullptr;
}

ClosedLoopCase ApplyCaseOverrides(ClosedLoopCase spec, const CaseOverrides& overrides) {
  return ApplyGivenSettings(std::move(spec), overrides.given());
}

std::vector<std::string> IntegratorsRunBy(const ClosedLoopCase& spec) {
  std::vector<std::string> names{spec.simulation.loop.name};
  if (spec.predictor.derivative_method != "analytic")
    names.push_back(spec.predictor.lookahead.name);
  return names;
}

}  // namespace lookahead
