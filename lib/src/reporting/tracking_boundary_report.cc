#include "lookahead/reporting/tracking_boundary_report.h"

#include <string>

#include "lookahead/io/json_summary.h"

namespace lookahead {

nlohmann::json TrackingBoundaryRowToJson(const TrackingBoundaryRow& row) {
  const std::string p = BoundaryParameterName(row.parameter);
  nlohmann::json j;
  if (row.parameter == BoundaryParameter::kHorizon) {
    j["alpha"] = row.alpha;
  } else {
    j["T"] = row.T;
  }
  j[p + "_grid"] = row.grid;
  nlohmann::json exponents = nlohmann::json::array();
  for (const double value : row.largest_exponent) exponents.push_back(NumberOrNull(value));
  j["largest_exponent"] = exponents;
  j[p + "_star"] = nlohmann::json::array();
  j["crossing_directions"] = nlohmann::json::array();
  j["simulation_checks"] = nlohmann::json::array();
  for (std::size_t i = 0; i < row.crossings.size(); ++i) {
    j[p + "_star"].push_back(row.crossings[i].location);
    j["crossing_directions"].push_back(row.crossings[i].direction);
    const TrackingCrossingCheck& c = row.checks[i];
    if (!c.simulated) {
      j["simulation_checks"].push_back({{"note", "not simulated: confirmation not requested"}});
      continue;
    }
    j["simulation_checks"].push_back({{p + "_below", NumberOrNull(c.below)},
                                      {"growth_rate_below", NumberOrNull(c.growth_rate_below)},
                                      {"exponent_below", NumberOrNull(c.exponent_below)},
                                      {p + "_above", NumberOrNull(c.above)},
                                      {"growth_rate_above", NumberOrNull(c.growth_rate_above)},
                                      {"exponent_above", NumberOrNull(c.exponent_above)},
                                      {"confirmed", c.confirmed}});
  }
  return j;
}

}  // namespace lookahead
