#pragma once
/// @file
/// The NMPC options in the study contract's summary.json shape (reporting layer).

#include <nlohmann/json.hpp>

#include "lookahead/nmpc/nmpc_options.h"

namespace lookahead {

/// The NMPC options under their case-file keys: horizon_steps, Q, R, terminal_weight,
/// max_iterations, tolerance, time_budget (null for none), hessian, warm_start,
/// accept_iteration_limit, and the box (input_lower, input_upper) when set.
nlohmann::json NmpcOptionsToJson(const NmpcOptions& options);

}  // namespace lookahead
