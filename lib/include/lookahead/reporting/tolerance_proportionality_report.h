#pragma once
/// @file
/// The tolerance-proportionality rows and fits as summary.json entries and a CSV table
/// (reporting layer).

#include <vector>

#include <nlohmann/json.hpp>

#include "lookahead/analysis/tolerance_proportionality.h"
#include "lookahead/io/csv_table.h"

namespace lookahead {

/// problem, integrator, sensitivity_error_control, rtol, atol, error_g, error_dgdu, steps.
nlohmann::json ToleranceRowToJson(const ToleranceRow& row);
/// problem, integrator, sensitivity_error_control, quantity, slope (null when absent), points.
nlohmann::json ToleranceFitToJson(const ToleranceFit& fit);
/// tolerance_proportionality.csv: the columns of ToleranceRowToJson.
CsvTable ToleranceProportionalityTable(const std::vector<ToleranceRow>& rows);

}  // namespace lookahead
