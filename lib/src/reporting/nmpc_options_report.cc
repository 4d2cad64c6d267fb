#include "lookahead/reporting/nmpc_options_report.h"

#include "lookahead/io/json_summary.h"

namespace lookahead {

nlohmann::json NmpcOptionsToJson(const NmpcOptions& options) {
  nlohmann::json json = {{"horizon_steps", options.horizon_steps},
                         {"terminal_weight", options.terminal_weight},
                         {"max_iterations", options.max_iterations},
                         {"tolerance", options.tolerance},
                         {"hessian", options.hessian},
                         {"warm_start", options.warm_start},
                         {"accept_iteration_limit", options.accept_iteration_limit}};
  json["Q"] = options.output_weight.size() ? VectorToJson(options.output_weight)
                                           : nlohmann::json("default (1)");
  json["R"] = options.input_change_weight.size() ? VectorToJson(options.input_change_weight)
                                                 : nlohmann::json("default (0.01)");
  json["time_budget"] = std::isfinite(options.time_budget) ? nlohmann::json(options.time_budget)
                                                           : nlohmann::json(nullptr);
  if (options.input_lower.size()) {
    json["input_lower"] = VectorToJson(options.input_lower);
    json["input_upper"] = VectorToJson(options.input_upper);
  }
  return json;
}

}  // namespace lookahead
