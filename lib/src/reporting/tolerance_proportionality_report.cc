#include "lookahead/reporting/tolerance_proportionality_report.h"

#include "lookahead/io/json_summary.h"

namespace lookahead {

nlohmann::json ToleranceRowToJson(const ToleranceRow& row) {
  return {{"problem", row.problem},
          {"integrator", row.integrator},
          {"sensitivity_error_control", row.sensitivity_error_control},
          {"rtol", row.rtol},
          {"atol", row.atol},
          {"error_g", NumberOrNull(row.error_g)},
          {"error_dgdu", NumberOrNull(row.error_dgdu)},
          {"steps", row.statistics.steps}};
}

nlohmann::json ToleranceFitToJson(const ToleranceFit& fit) {
  return {{"problem", fit.problem},
          {"integrator", fit.integrator},
          {"sensitivity_error_control", fit.sensitivity_error_control},
          {"quantity", fit.quantity},
          {"slope", fit.slope ? nlohmann::json(*fit.slope) : nlohmann::json()},
          {"points", fit.points}};
}

CsvTable ToleranceProportionalityTable(const std::vector<ToleranceRow>& rows) {
  CsvTable table({"problem", "integrator", "sensitivity_error_control", "rtol", "atol",
                  "error_g", "error_dgdu", "steps"});
  for (const ToleranceRow& r : rows) {
    table.AddMixedRow({r.problem, r.integrator, r.sensitivity_error_control ? 1.0 : 0.0, r.rtol,
                       r.atol, r.error_g, r.error_dgdu, static_cast<double>(r.statistics.steps)});
  }
  return table;
}

}  // namespace lookahead
