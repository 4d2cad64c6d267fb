#include "lookahead/control/newton_step.h"

#include "lookahead/core/validation.h"

namespace lookahead {

double NewtonStepConfig::damping_or_default() const { return damping.value_or(kDefaultDamping); }

double NewtonStepConfig::cutoff_or_default() const {
  return singular_value_cutoff.value_or(kDefaultSingularValueCutoff);
}

NewtonStepConfig::Method ParseNewtonStepMethod(const std::string& name) {
  if (name == "lu") return NewtonStepConfig::Method::kLu;
  if (name == "damped") return NewtonStepConfig::Method::kDamped;
  if (name == "pinv") return NewtonStepConfig::Method::kPseudoInverse;
  ThrowInvalidArgument("NewtonStepConfig", "method", "\"" + name + "\"",
                       "one of lu, damped, pinv");
}

std::string NewtonStepMethodName(NewtonStepConfig::Method method) {
  switch (method) {
    case NewtonStepConfig::Method::kLu: return "lu";
    case NewtonStepConfig::Method::kDamped: return "damped";
    case NewtonStepConfig::Method::kPseudoInverse: return "pinv";
  }
  return "lu";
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
