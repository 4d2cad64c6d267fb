#include "lookahead/nmpc/nmpc_options.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr const char* kNmpcOptionsContext = "NmpcOptions";

void RequireWeights(const Vector& weights, const char* name, int expected_size) {
  if (weights.size() == 0) return;
  RequireDimension(kNmpcOptionsContext, name, weights.size(), expected_size);
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    RequireNonNegative(kNmpcOptionsContext, std::string(name) + "[" + std::to_string(i) + "]",
                       weights(i));
  }
}

}  // namespace

const std::vector<std::string>& NmpcHessianNames() {
  static const std::vector<std::string> names = {"limited-memory", "gauss-newton", "exact"};
  return names;
}

void ValidateNmpcOptions(const NmpcOptions& options, int input_dimension, int output_dimension) {
  if (options.horizon_steps < 1) {
    ThrowInvalidArgument(kNmpcOptionsContext, "horizon_steps",
                         std::to_string(options.horizon_steps), ">= 1");
  }
  RequireWeights(options.output_weight, "output_weight", output_dimension);
  RequireWeights(options.input_change_weight, "input_change_weight", input_dimension);
  RequireNonNegative(kNmpcOptionsContext, "terminal_weight", options.terminal_weight);
  const bool has_lower = options.input_lower.size() > 0;
  const bool has_upper = options.input_upper.size() > 0;
  if (has_lower != has_upper) {
    ThrowInvalidArgument(kNmpcOptionsContext, has_lower ? "input_upper size" : "input_lower size",
                         "0", "the input dimension " + std::to_string(input_dimension) +
                                  " when the other bound is given");
  }
  if (has_lower) {
    RequireDimension(kNmpcOptionsContext, "input_lower", options.input_lower.size(),
                     input_dimension);
    RequireDimension(kNmpcOptionsContext, "input_upper", options.input_upper.size(),
                     input_dimension);
    for (Eigen::Index i = 0; i < options.input_lower.size(); ++i) {
      const std::string index = "[" + std::to_string(i) + "]";
      const double lower = options.input_lower(i);
      const double upper = options.input_upper(i);
      if (std::isnan(lower) || lower == INFINITY) {
        ThrowInvalidArgument(kNmpcOptionsContext, "input_lower" + index, FormatNumber(lower),
                             "a number or -inf");
      }
      if (std::isnan(upper) || upper == -INFINITY) {
        ThrowInvalidArgument(kNmpcOptionsContext, "input_upper" + index, FormatNumber(upper),
                             "a number or +inf");
      }
      if (!(lower < upper)) {
        ThrowInvalidArgument(kNmpcOptionsContext, "input_lower" + index, FormatNumber(lower),
                             "< input_upper" + index + " = " + FormatNumber(upper));
      }
    }
  }
  RequirePositive(kNmpcOptionsContext, "tolerance", options.tolerance);
  if (options.max_iterations < 1) {
    ThrowInvalidArgument(kNmpcOptionsContext, "max_iterations",
                         std::to_string(options.max_iterations), ">= 1");
  }
  if (!(options.time_budget > 0.0) || std::isnan(options.time_budget)) {
    ThrowInvalidArgument(kNmpcOptionsContext, "time_budget", FormatNumber(options.time_budget),
                         "> 0 (CPU seconds; inf: none)");
  }
  const auto& names = NmpcHessianNames();
  if (std::find(names.begin(), names.end(), options.hessian) == names.end()) {
    ThrowInvalidArgument(kNmpcOptionsContext, "hessian", "\"" + options.hessian + "\"",
                         "one of \"limited-memory\", \"gauss-newton\", \"exact\"");
  }
}

}  // namespace lookahead
