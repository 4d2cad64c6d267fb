#pragma once
/// @file
/// A tracking boundary search's rows (tracking_boundary.h) in summary.json's shape.

#include <nlohmann/json.hpp>

#include "lookahead/analysis/tracking_boundary.h"

namespace lookahead {

/// The row as JSON, with P = "T" or "alpha": alpha (search in T) or T (search in alpha),
/// P_grid and largest_exponent (lambda_1 on the grid, 1/s), P_star (the crossings),
/// crossing_directions (+1: tracking lost as P grows), simulation_checks (per crossing
/// {P_below, growth_rate_below, exponent_below, P_above, growth_rate_above, exponent_above,
/// confirmed}, or {"note"} when not simulated). Non-finite numbers are null.
/// @param row the row.
nlohmann::json TrackingBoundaryRowToJson(const TrackingBoundaryRow& row);

}  // namespace lookahead
