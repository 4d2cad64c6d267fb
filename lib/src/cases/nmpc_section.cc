#include "nmpc_section.h"

#include <cmath>

#include "lookahead/core/validation.h"

namespace lookahead::cases_internal {
namespace {

constexpr const char* kNmpcKind =
    "controller.kind = \"nmpc\" (the NMPC reads [nmpc] and the box of "
    "[controller.input_limits])";

// A number or one entry per component, each finite and >= 0.
Vector Weights(SectionReader& table, const std::string& key, int size) {
  const Vector weights = table.NumberOrVector(key, size);
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (!(weights(i) >= 0.0)) {
      table.FailAt(key, key + "[" + std::to_string(i) + "] = " + FormatNumber(weights(i)) +
                            "; must be >= 0");
    }
  }
  return weights;
}

}  // namespace

const std::vector<std::string>& ControllerKindNames() {
  static const std::vector<std::string> kNames = {"newton-flow", "nmpc"};
  return kNames;
}

void ReadNmpcController(SectionReader controller, NmpcOptions& options, int k) {
  controller.Choice("kind", ControllerKindNames());
  for (const char* key : {"T", "alpha", "alpha_schedule", "preview", "derivative_method", "law",
                          "newton", "newton_damping", "newton_cutoff"}) {
    controller.Refuse(key, kNmpcKind);
  }
  if (std::optional<SectionReader> limits = controller.OptionalTable("input_limits")) {
    limits->Refuse("gamma", "the NMPC keeps the box as a constraint of its problem, with no "
                            "barrier (gamma is the barrier's)");
    options.input_lower = limits->NumberOrVector("lower", k);
    options.input_upper = limits->NumberOrVector("upper", k);
    for (int i = 0; i < k; ++i) {
      if (!(options.input_lower(i) < options.input_upper(i))) {
        limits->FailAt("upper", "upper[" + std::to_string(i) + "] = " +
                                    FormatNumber(options.input_upper(i)) + " must be > lower[" +
                                    std::to_string(i) + "] = " +
                                    FormatNumber(options.input_lower(i)));
      }
    }
    limits->Finish({"lower", "upper"});
  }
  controller.Finish({"kind", "input_limits"});
}

void ReadNmpcSection(std::optional<SectionReader> table, NmpcOptions& options, int k, int p) {
  if (!table) return;
  options.horizon_steps =
      table->OptionalInteger("horizon_steps", 1, 100000).value_or(options.horizon_steps);
  if (table->Has("Q")) options.output_weight = Weights(*table, "Q", p);
  if (table->Has("R")) options.input_change_weight = Weights(*table, "R", k);
  options.terminal_weight = table->Number("terminal_weight", options.terminal_weight);
  if (!(options.terminal_weight >= 0.0)) table->FailAt("terminal_weight", "must be >= 0");
  options.max_iterations =
      table->OptionalInteger("max_iterations", 1, 1000000).value_or(options.max_iterations);
  options.tolerance = table->Number("tolerance", options.tolerance);
  if (!(options.tolerance > 0.0)) table->FailAt("tolerance", "must be > 0");
  if (std::optional<double> budget = table->OptionalNumber("time_budget")) {
    if (!(*budget > 0.0)) table->FailAt("time_budget", "must be > 0 (CPU seconds per solve)");
    options.time_budget = *budget;
  }
  options.hessian = table->OptionalChoice("hessian", NmpcHessianNames()).value_or(options.hessian);
  options.warm_start = table->OptionalBoolean("warm_start").value_or(options.warm_start);
  options.accept_iteration_limit =
      table->OptionalBoolean("accept_iteration_limit").value_or(options.accept_iteration_limit);
  table->Finish({"horizon_steps", "Q", "R", "terminal_weight", "max_iterations", "tolerance",
                 "time_budget", "hessian", "warm_start", "accept_iteration_limit"});
}

}  // namespace lookahead::cases_internal
