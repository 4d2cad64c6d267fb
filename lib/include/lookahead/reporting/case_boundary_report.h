#pragma once
/// @file
/// A boundary search's rows in the study contract's summary.json shape (reporting layer).

#include <nlohmann/json.hpp>

#include "lookahead/analysis/case_boundary.h"

namespace lookahead {

/// The row as JSON: plant, alpha (search in T) or T (search in alpha), loop_integrator, dt
/// (null for the continuous loop), sample_period (only for a sampled loop), lookahead_integrator ("exact" for the analytic method),
/// lookahead_steps (null unless fixed-step by count; lookahead_step_size when by size),
/// derivative_method, rtol and atol (adaptive lookahead), then with P = "T" or "alpha":
/// P_star (the crossings), crossing_directions, P_star_analytic, P_star_minus_analytic (the
/// last crossing minus it; null without either), simulation_checks (per crossing {"note"} or
/// {P_below, growth_rate_below, predicted_below, P_above, growth_rate_above, predicted_above,
/// confirmed}). Non-finite numbers are null.
nlohmann::json CaseBoundaryRowToJson(const CaseBoundaryRow& row);

}  // namespace lookahead
