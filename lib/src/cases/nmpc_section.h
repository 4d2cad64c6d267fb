#pragma once
// The NMPC of a case file: controller.kind = "nmpc", the box of [controller.input_limits] and
// the [nmpc] table.
//   [controller]   kind = "nmpc"; [controller.input_limits] lower, upper (the NMPC's box;
//                  gamma is the barrier's and is refused); the Newton-flow keys are refused
//   [nmpc]         horizon_steps (>= 1), Q (diag, a number or p numbers >= 0), R (diag, a
//                  number or k numbers >= 0), terminal_weight (>= 0), max_iterations (>= 1),
//                  tolerance (> 0), time_budget (CPU seconds > 0), hessian
//                  ("limited-memory" | "gauss-newton" | "exact"), warm_start,
//                  accept_iteration_limit

#include <string>
#include <vector>

#include "lookahead/nmpc/nmpc_options.h"
#include "section_reader.h"

namespace lookahead::cases_internal {

/// The values of controller.kind.
const std::vector<std::string>& ControllerKindNames();

/// Reads [controller] of kind "nmpc" (kind, input_limits) into options' box, refusing the
/// Newton-flow keys. @throws CaseFileError at the offending key.
void ReadNmpcController(SectionReader controller, NmpcOptions& options, int k);

/// Reads [nmpc] (may be absent: the defaults) for k inputs and p outputs, every value checked
/// at its key. @throws CaseFileError at the offending key.
void ReadNmpcSection(std::optional<SectionReader> table, NmpcOptions& options, int k, int p);

}  // namespace lookahead::cases_internal
