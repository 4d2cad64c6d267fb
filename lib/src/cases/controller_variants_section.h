#pragma once
// The controller variants of a case file's [controller] table: the flow law, the
// Newton step and the input limits kept by the integral control barrier function.
//   law             "paper" | "feedforward" (default paper)
//   newton          "lu" | "damped" | "pinv" (default lu)
//   newton_damping  lambda > 0, with newton = "damped" only
//   newton_cutoff   the relative singular-value cut-off in (0, 1), with newton = "pinv" only
//   [controller.input_limits]  lower, upper (arrays of k numbers, or one number for every
//                   input; lower < upper), gamma > 0 (default 20, as --barrier-gamma)

#include <string>
#include <vector>

#include "lookahead/simulation/closed_loop_case.h"
#include "section_reader.h"

namespace lookahead::cases_internal {

/// The keys of [controller] that ReadControllerVariants reads.
const std::vector<std::string>& ControllerVariantKeys();

/// Reads law, newton, newton_damping, newton_cutoff and [controller.input_limits] into `c`, for
/// a plant with k inputs. A setting that does not apply (a damping without newton = "damped", a
/// cut-off without "pinv") is refused, never ignored. Every built-in and expression reference
/// gives r'(t) in closed form (Reference::Derivative), so the feed-forward law takes any
/// [reference]. @throws CaseFileError at the offending key.
void ReadControllerVariants(SectionReader& controller, ClosedLoopCase& c, int k);

/// Refuses every controller variant key of a memoryless case (its flow has no lookahead).
void RefuseControllerVariants(const SectionReader& controller, const std::string& why);

/// The variants of `c` under the case-file keys, for a summary: {"law", "newton"} and, when
/// they apply, "newton_damping" (newton damped), "newton_cutoff" (pinv) and "input_limits"
/// {"lower", "upper", "gamma"} (a box is set). Written back as [controller] keys, it reads as
/// the same settings (a null damping or cut-off is the default, written as no key).
nlohmann::json ControllerVariantsToJson(const ClosedLoopCase& c);

}  // namespace lookahead::cases_internal
