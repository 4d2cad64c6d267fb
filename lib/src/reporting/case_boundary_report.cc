#include "lookahead/reporting/case_boundary_report.h"

#include <string>

#include "lookahead/integrators/integrator_config.h"
#include "lookahead/io/json_summary.h"

namespace lookahead {
namespace {

nlohmann::json CheckJson(const CrossingCheck& c, const std::string& p) {
  if (!c.simulated) return {{"note", c.note}};
  return {{p + "_below", NumberOrNull(c.below)},
          {"growth_rate_below", NumberOrNull(c.growth_rate_below)},
          {"predicted_below", NumberOrNull(c.predicted_below)},
          {p + "_above", NumberOrNull(c.above)},
          {"growth_rate_above", NumberOrNull(c.growth_rate_above)},
          {"predicted_above", NumberOrNull(c.predicted_above)},
          {"confirmed", c.confirmed}};
}

}  // namespace

nlohmann::json CaseBoundaryRowToJson(const CaseBoundaryRow& row) {
  const std::string p = BoundaryParameterName(row.parameter);
  const IntegratorConfig& lookahead = row.lookahead.integrator;
  const bool exact = IsExactLookahead(row.lookahead);
  const bool fixed_step = !exact && IsFixedStepIntegratorName(lookahead.name);
  nlohmann::json j;
  j["plant"] = row.plant;
  if (row.parameter == BoundaryParameter::kHorizon) {
    j["alpha"] = row.alpha;
  } else {
    j["T"] = row.T;
  }
  j["loop_integrator"] = row.loop.integrator;
  j["dt"] = row.discretization.scheme == LoopScheme::kContinuous ? nlohmann::json()
                                                                 : nlohmann::json(row.loop.dt);
  if (row.loop.sample_period) j["sample_period"] = *row.loop.sample_period;
  j["lookahead_integrator"] = exact ? std::string("exact") : lookahead.name;
  j["lookahead_steps"] = fixed_step && !lookahead.step_size
                             ? nlohmann::json(lookahead.step_count.value_or(100))
                             : nlohmann::json();
  if (fixed_step && lookahead.step_size) j["lookahead_step_size"] = *lookahead.step_size;
  j["derivative_method"] = row.lookahead.derivative_method;
  if (!exact && !IsFixedStepIntegratorName(lookahead.name)) {
    j["rtol"] = lookahead.rtol;
    j["atol"] = lookahead.atol;
  }
  nlohmann::json locations = nlohmann::json::array();
  nlohmann::json directions = nlohmann::json::array();
  for (const Crossing& c : row.crossings) {
    locations.push_back(c.location);
    directions.push_back(c.direction);
  }
  j[p + "_star"] = locations;
  j["crossing_directions"] = directions;
  j[p + "_star_analytic"] = row.analytic ? NumberOrNull(*row.analytic) : nlohmann::json();
  j[p + "_star_minus_analytic"] = row.analytic && !row.crossings.empty()
                                      ? NumberOrNull(row.crossings.back().location - *row.analytic)
                                      : nlohmann::json();
  nlohmann::json checks = nlohmann::json::array();
  for (const CrossingCheck& c : row.checks) checks.push_back(CheckJson(c, p));
  j["simulation_checks"] = checks;
  return j;
}

}  // namespace lookahead
