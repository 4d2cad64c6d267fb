#include "controller_variants_section.h"

#include "lookahead/core/validation.h"
#include "lookahead/io/json_summary.h"

namespace lookahead::cases_internal {
namespace {

// newton_damping / newton_cutoff: read, and refused unless the method is `method`.
std::optional<double> MethodSetting(SectionReader& controller, const std::string& key,
                                    const std::string& method, const std::string& chosen,
                                    const std::string& what) {
  const std::optional<double> value = controller.OptionalNumber(key);
  if (value && chosen != method) {
    controller.FailAt(key, "given with newton = \"" + method + "\" only (newton = \"" + chosen +
                               "\" has no " + what + ")");
  }
  return value;
}

// [controller.input_limits]: lower, upper, gamma.
InputLimits ReadInputLimits(SectionReader limits, int k) {
  InputLimits box;
  box.lower = limits.NumberOrVector("lower", k);
  box.upper = limits.NumberOrVector("upper", k);
  for (int i = 0; i < k; ++i) {
    if (!(box.lower(i) < box.upper(i))) {
      limits.FailAt("upper", "upper[" + std::to_string(i) + "] = " + FormatNumber(box.upper(i)) +
                                 " must be > lower[" + std::to_string(i) +
                                 "] = " + FormatNumber(box.lower(i)));
    }
  }
  box.gamma = limits.Number("gamma", box.gamma);
  if (!(box.gamma > 0.0)) {
    limits.FailAt("gamma", FormatNumber(box.gamma) + "; the barrier's gamma must be > 0");
  }
  limits.Finish({"lower", "upper", "gamma"});
  return box;
}

}  // namespace

const std::vector<std::string>& ControllerVariantKeys() {
  static const std::vector<std::string> kKeys = {"law", "newton", "newton_damping",
                                                 "newton_cutoff", "input_limits"};
  return kKeys;
}

void ReadControllerVariants(SectionReader& controller, ClosedLoopCase& c, int k) {
  c.law = ParseControlLaw(controller.OptionalChoice("law", ControlLawNames()).value_or("paper"));
  const std::string newton = controller.OptionalChoice("newton", NewtonStepMethodNames()).value_or("lu");
  c.newton.method = ParseNewtonStepMethod(newton);
  c.newton.damping = MethodSetting(controller, "newton_damping", "damped", newton, "damping");
  if (c.newton.damping && !(*c.newton.damping > 0.0)) {
    controller.FailAt("newton_damping", FormatNumber(*c.newton.damping) + "; must be > 0");
  }
  c.newton.singular_value_cutoff =
      MethodSetting(controller, "newton_cutoff", "pinv", newton, "cut-off");
  if (c.newton.singular_value_cutoff &&
      !(*c.newton.singular_value_cutoff > 0.0 && *c.newton.singular_value_cutoff < 1.0)) {
    controller.FailAt("newton_cutoff",
                      FormatNumber(*c.newton.singular_value_cutoff) + "; must be in (0, 1)");
  }
  if (std::optional<SectionReader> limits = controller.OptionalTable("input_limits")) {
    c.input_limits = ReadInputLimits(*limits, k);
  }
}

void RefuseControllerVariants(const SectionReader& controller, const std::string& why) {
  for (const std::string& key : ControllerVariantKeys()) controller.Refuse(key, why);
}

nlohmann::json ControllerVariantsToJson(const ClosedLoopCase& c) {
  nlohmann::json json = {{"law", ControlLawName(c.law)},
                         {"newton", NewtonStepMethodName(c.newton.method)}};
  if (c.newton.damping) json["newton_damping"] = *c.newton.damping;
  if (c.newton.singular_value_cutoff) json["newton_cutoff"] = *c.newton.singular_value_cutoff;
  if (c.input_limits.has_box()) {
    json["input_limits"] = {{"lower", VectorToJson(c.input_limits.lower)},
                            {"upper", VectorToJson(c.input_limits.upper)},
                            {"gamma", c.input_limits.gamma}};
  }
  return json;
}

}  // namespace lookahead::cases_internal
