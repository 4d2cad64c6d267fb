#pragma once
/// @file
/// The lookahead comparison's rows as summary.json entries and CSV tables (reporting layer).

#include <vector>

#include <nlohmann/json.hpp>

#include "lookahead/analysis/lookahead_comparison.h"
#include "lookahead/io/csv_table.h"

namespace lookahead {

/// The `work_precision` row: problem, integrator, setting, step_count, tolerance, error_g,
/// error_dgdu, error_dgdx, seconds_per_eval, rhs_evals, sensitivity_rhs_evals, jacobian_evals,
/// steps, rejected_steps, status ("ok" or "diverged"), reason (non-finite numbers as null).
nlohmann::json WorkPrecisionRowToJson(const WorkPrecisionRow& row);
/// The `orders` row: problem, integrator, quantity, order (null when absent), expected_order,
/// step_counts_used, error_floor.
nlohmann::json OrderRowToJson(const OrderRow& row);
/// The `sensitivity_agreement` row: problem, T, method_a, method_b, max_rel_diff_dgdu.
nlohmann::json AgreementRowToJson(const AgreementRow& row);

/// CSV tables with the study's columns: work_precision.csv (problem, integrator, setting,
/// step_count, tolerance, error_g, error_dgdu, error_dgdx, seconds_per_eval, rhs_evals,
/// sensitivity_rhs_evals, jacobian_evals, steps, status), orders.csv (problem, integrator, quantity,
/// observed_order, expected_order, points), sensitivity_agreement.csv (problem, T, method_a,
/// method_b, max_rel_diff).
///@{
CsvTable WorkPrecisionTable(const std::vector<WorkPrecisionRow>& rows);
CsvTable OrdersTable(const std::vector<OrderRow>& rows);
CsvTable AgreementTable(const std::vector<AgreementRow>& rows);
///@}

}  // namespace lookahead
