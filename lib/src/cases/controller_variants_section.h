#pragma once
// The controller variants of a case file's [controller] table: the flow law, the Newton step
// and the input limits kept by the integral control barrier function (law, newton,
// newton_damping, newton_cutoff, [controller.input_limits] lower, upper, gamma). They are
// settings of the schema (case_settings.h), read by settings_section.h; here are the keys a
// memoryless case refuses and their summary.

#include <string>
#include <vector>

#include "lookahead/simulation/closed_loop_case.h"
#include "section_reader.h"

namespace lookahead::cases_internal {

/// The keys of [controller] that are controller variants (a memoryless case refuses them).
const std::vector<std::string>& ControllerVariantKeys();

/// Refuses every controller variant key of a memoryless case (its flow has no lookahead).
void RefuseControllerVariants(const SectionReader& controller, const std::string& why);

/// The variants of `c` under the case-file keys, for a summary: {"law", "newton"} and, when
/// they apply, "newton_damping" (newton damped), "newton_cutoff" (pinv) and "input_limits"
/// {"lower", "upper", "gamma"} (a box is set). Written back as [controller] keys, it reads as
/// the same settings (a null damping or cut-off is the default, written as no key).
nlohmann::json ControllerVariantsToJson(const ClosedLoopCase& c);

}  // namespace lookahead::cases_internal
