#include "lookahead/reporting/lookahead_comparison_report.h"

#include <limits>

#include "lookahead/io/json_summary.h"

namespace lookahead {
namespace {

// An unset setting in a CSV cell.
constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

}  // namespace

nlohmann::json WorkPrecisionRowToJson(const WorkPrecisionRow& row) {
  const ComparisonSetting& s = row.setting;
  return {{"problem", row.problem},
          {"integrator", s.config.name},
          {"setting", s.label},
          {"step_count", s.step_count ? nlohmann::json(*s.step_count) : nlohmann::json()},
          {"tolerance", s.tolerance ? nlohmann::json(*s.tolerance) : nlohmann::json()},
          {"error_g", NumberOrNull(row.error_g)},
          {"error_dgdu", NumberOrNull(row.error_dgdu)},
          {"error_dgdx", NumberOrNull(row.error_dgdx)},
          {"seconds_per_eval", NumberOrNull(row.seconds_per_eval)},
          {"rhs_evals", row.statistics.rhs_evaluations},
          {"sensitivity_rhs_evals", row.statistics.sensitivity_rhs_evaluations},
          {"jacobian_evals", row.statistics.jacobian_evaluations},
          {"steps", row.statistics.steps},
          {"rejected_steps", row.statistics.rejected_steps},
          {"status", row.diverged ? "diverged" : "ok"},
          {"reason", row.reason}};
}

nlohmann::json OrderRowToJson(const OrderRow& row) {
  return {{"problem", row.problem},
          {"integrator", row.integrator},
          {"quantity", row.quantity},
          {"order", row.order ? nlohmann::json(*row.order) : nlohmann::json()},
          {"order_with_next_term", row.order_with_next_term
                                       ? nlohmann::json(*row.order_with_next_term)
                                       : nlohmann::json()},
          {"next_term_coefficient", row.next_term_coefficient
                                        ? nlohmann::json(*row.next_term_coefficient)
                                        : nlohmann::json()},
          {"expected_order", row.expected},
          {"step_counts_used", row.step_counts},
          {"error_floor", row.floor}};
}

nlohmann::json AgreementRowToJson(const AgreementRow& row) {
  return {{"problem", row.problem},
          {"T", row.T},
          {"method_a", row.method_a},
          {"method_b", row.method_b},
          {"max_rel_diff_dgdu", row.difference}};
}

CsvTable WorkPrecisionTable(const std::vector<WorkPrecisionRow>& rows) {
  CsvTable table({"problem", "integrator", "setting", "step_count", "tolerance", "error_g",
                  "error_dgdu", "error_dgdx", "seconds_per_eval", "rhs_evals",
                  "sensitivity_rhs_evals", "jacobian_evals", "steps", "status"});
  for (const WorkPrecisionRow& m : rows) {
    const auto count = [](std::int64_t value) { return static_cast<double>(value); };
    table.AddMixedRow({m.problem, m.setting.config.name, m.setting.label,
                       m.setting.step_count ? double(*m.setting.step_count) : kNoValue,
                       m.setting.tolerance.value_or(kNoValue), m.error_g, m.error_dgdu,
                       m.error_dgdx,
                       m.seconds_per_eval, count(m.statistics.rhs_evaluations),
                       count(m.statistics.sensitivity_rhs_evaluations),
                       count(m.statistics.jacobian_evaluations), count(m.statistics.steps),
                       std::string(m.diverged ? "diverged" : "ok")});
  }
  return table;
}

CsvTable OrdersTable(const std::vector<OrderRow>& rows) {
  CsvTable table(
      {"problem", "integrator", "quantity", "observed_order", "order_with_next_term",
       "next_term_coefficient", "expected_order", "points"});
  for (const OrderRow& f : rows) {
    table.AddMixedRow({f.problem, f.integrator, f.quantity, f.order.value_or(kNoValue),
                       f.order_with_next_term.value_or(kNoValue),
                       f.next_term_coefficient.value_or(kNoValue), double(f.expected),
                       double(f.step_counts.size())});
  }
  return table;
}

CsvTable AgreementTable(const std::vector<AgreementRow>& rows) {
  CsvTable table({"problem", "T", "method_a", "method_b", "max_rel_diff"});
  for (const AgreementRow& r : rows) {
    table.AddMixedRow({r.problem, r.T, r.method_a, r.method_b, r.difference});
  }
  return table;
}

}  // namespace lookahead
