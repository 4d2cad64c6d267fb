#include "lookahead/control/newton_step.h"

#include "lookahead/core/name_table.h"
#include "lookahead/core/validation.h"

namespace lookahead {

double NewtonStepConfig::damping_or_default() const { return damping.value_or(kDefaultDamping); }

double NewtonStepConfig::cutoff_or_default() const {
  return singular_value_cutoff.value_or(kDefaultSingularValueCutoff);
}

namespace {

constexpr NamedValue<NewtonStepConfig::Method> kNewtonStepMethods[] = {
    {"lu", NewtonStepConfig::Method::kLu},
    {"damped", NewtonStepConfig::Method::kDamped},
    {"pinv", NewtonStepConfig::Method::kPseudoInverse}};

}  // namespace

const std::vector<std::string>& NewtonStepMethodNames() {
  static const std::vector<std::string> kNames = NamesOf(kNewtonStepMethods);
  return kNames;
}

NewtonStepConfig::Method ParseNewtonStepMethod(const std::string& name) {
  return ParseNamed(kNewtonStepMethods, name, "NewtonStepConfig", "method");
}

std::string NewtonStepMethodName(NewtonStepConfig::Method method) {
  return NameOf(kNewtonStepMethods, method);
}

void ValidateNewtonStepConfig(const NewtonStepConfig& config) {
  constexpr const char* kContext = "NewtonStepConfig";
  const std::string method = NewtonStepMethodName(config.method);
  if (config.damping) {
    if (config.method != NewtonStepConfig::Method::kDamped) {
      ThrowInvalidArgument(kContext, "damping", FormatNumber(*config.damping),
                           "unset with method = " + method + " (only damped reads it)");
    }
    RequirePositive(kContext, "damping", *config.damping);
  }
  if (config.singular_value_cutoff) {
    const double cutoff = *config.singular_value_cutoff;
    if (config.method != NewtonStepConfig::Method::kPseudoInverse) {
      ThrowInvalidArgument(kContext, "singular_value_cutoff", FormatNumber(cutoff),
                           "unset with method = " + method + " (only pinv reads it)");
    }
    if (!(cutoff > 0.0 && cutoff < 1.0)) {
      ThrowInvalidArgument(kContext, "singular_value_cutoff", FormatNumber(cutoff),
                           "in (0, 1)");
    }
  }
}

}  // namespace lookahead
