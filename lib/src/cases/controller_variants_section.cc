#include "controller_variants_section.h"

#include "lookahead/core/validation.h"
#include "lookahead/io/json_summary.h"

namespace lookahead::cases_internal {

const std::vector<std::string>& ControllerVariantKeys() {
  static const std::vector<std::string> kKeys = {"law", "newton", "newton_damping",
                                                 "newton_cutoff", "input_limits"};
  return kKeys;
}

void RefuseControllerVariants(const SectionReader& controller, const std::string& why) {
  for (const std::string& key : ControllerVariantKeys()) controller.Refuse(key, why);
}

nlohmann::json ControllerVariantsToJson(const ClosedLoopCase& c) {
  nlohmann::json json = {{"law", ControlLawName(c.controller.law)},
                         {"newton", NewtonStepMethodName(c.controller.newton.method)}};
  if (c.controller.newton.damping) json["newton_damping"] = *c.controller.newton.damping;
  if (c.controller.newton.singular_value_cutoff)
    json["newton_cutoff"] = *c.controller.newton.singular_value_cutoff;
  if (c.controller.input_limits.has_box()) {
    json["input_limits"] = {{"lower", VectorToJson(c.controller.input_limits.lower)},
                            {"upper", VectorToJson(c.controller.input_limits.upper)},
                            {"gamma", c.controller.input_limits.gamma}};
  }
  return json;
}

}  // namespace lookahead::cases_internal
