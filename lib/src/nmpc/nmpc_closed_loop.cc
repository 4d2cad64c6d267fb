#include "lookahead/nmpc/nmpc_closed_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/simulation/interval_integrators.h"
#include "lookahead/simulation/sample_recorder.h"

namespace lookahead {
namespace {

constexpr const char* kSimulateNmpcContext = "SimulateNmpc";
constexpr double kLoopNaN = std::numeric_limits<double>::quiet_NaN();

void CheckNmpcLoop(const Plant& plant, const NmpcController& controller,
                   const Reference& reference, const VectorConstRef& x0,
                   const VectorConstRef& u0, const SimulationConfig& config) {
  ValidateSimulationConfig(config);
  if (!config.sample_period) {
    ThrowInvalidArgument(kSimulateNmpcContext, "sample_period", "unset",
                         "the controller's sample period " +
                             FormatNumber(controller.sample_period()));
  }
  const double h = *config.sample_period;
  if (std::abs(h - controller.sample_period()) >
      64.0 * std::numeric_limits<double>::epsilon() * h) {
    ThrowInvalidArgument(kSimulateNmpcContext, "sample_period", FormatNumber(h),
                         "the controller's sample period " +
                             FormatNumber(controller.sample_period()));
  }
  if (config.measurement_noise.enabled()) {
    ThrowInvalidArgument(kSimulateNmpcContext, "measurement_noise.standard_deviation",
                         FormatNumber(config.measurement_noise.standard_deviation),
                         "0 (not supported with the NMPC)");
  }
  if (config.input_delay_samples != 0) {
    ThrowInvalidArgument(kSimulateNmpcContext, "input_delay_samples",
                         std::to_string(config.input_delay_samples),
                         "0 (not supported with the NMPC)");
  }
  const Plant& model = controller.plant();
  if (&model != &plant && !config.allow_model_mismatch) {
    ThrowInvalidArgument(kSimulateNmpcContext, "plant", plant.name(),
                         "the controller's plant (" + model.name() +
                             "), unless allow_model_mismatch is set");
  }
  RequireDimension(kSimulateNmpcContext, "plant state dimension", plant.state_dimension(),
                   model.state_dimension());
  RequireDimension(kSimulateNmpcContext, "plant input dimension", plant.input_dimension(),
                   model.input_dimension());
  if (&controller.reference() != &reference) {
    ThrowInvalidArgument(kSimulateNmpcContext, "reference", reference.Describe(),
                         "the controller's reference (" + controller.reference().Describe() +
                             ")");
  }
  RequireDimension(kSimulateNmpcContext, "x0", x0.size(), plant.state_dimension());
  RequireDimension(kSimulateNmpcContext, "u0", u0.size(), plant.input_dimension());
  RequireFinite(kSimulateNmpcContext, "x0", x0);
  RequireFinite(kSimulateNmpcContext, "u0", u0);
}

void MarkNmpcDiverged(SimulationResult& result, double t, std::string reason,
                      RunStatus status = RunStatus::kDiverged) {
  result.diverged = true;
  result.status = status;
  result.divergence_time = t;
  result.divergence_reason = std::move(reason);
}

// Simulate's divergence rule on (x, u): non-finite, or |z|_inf above the bound.
bool Diverges(const Vector& x, const Vector& u, double bound, std::string& reason) {
  if (!x.allFinite() || !u.allFinite()) {
    reason = "non-finite state";
    return true;
  }
  const double norm = std::max(x.lpNorm<Eigen::Infinity>(), u.lpNorm<Eigen::Infinity>());
  if (norm > bound) {
    reason = "|z|_inf = " + FormatNumber(norm) + " above divergence_bound = " +
             FormatNumber(bound);
    return true;
  }
  return false;
}

}  // namespace

NmpcSimulationResult SimulateNmpc(const Plant& plant, NmpcController& controller,
                                  const Reference& reference, const VectorConstRef& x0,
                                  const VectorConstRef& u0, const SimulationConfig& config) {
  CheckNmpcLoop(plant, controller, reference, x0, u0, config);
  const SimulationConfig resolved = ResolveSimulationConfig(config);
  const double h = *resolved.sample_period;
  const FixedStepGrid grid(resolved.t_initial, resolved.t_final,
                           FixedStepSettings{h, std::nullopt});
  const std::int64_t intervals = grid.step_count();
  const auto stride = static_cast<std::int64_t>(std::llround(resolved.output_step / h));

  NmpcSimulationResult run;
  SimulationResult& result = run.trajectory;
  result.t_initial = config.t_initial;
  result.t_final = config.t_final;
  result.output_step = resolved.output_step;
  result.loop_step_size = resolved.loop.step_size ? *resolved.loop.step_size : kLoopNaN;
  result.divergence_time = kLoopNaN;
  SampleRecorder recorder(plant, reference, intervals / stride + 2, result);
  IntervalIntegrators loop(resolved.loop, grid);
  run.solves.reserve(static_cast<std::size_t>(intervals + 1));

  controller.Reset();
  Vector x = x0;
  Vector u = u0;
  std::string reason;
  for (std::int64_t j = 0;; ++j) {
    const double t = grid.time(j);
    const NmpcSolveReport& solve = controller.Solve(t, x, u);
    run.solves.push_back(NmpcSolveRecord{solve.cpu_seconds, solve.iterations, solve.applied,
                                         solve.budget_exceeded, solve.iteration_limited,
                                         solve.status});
    u = solve.input;
    if (j % stride == 0 || j == intervals) recorder.Record(t, x, u);
    if (j == intervals) break;
    const double t_next = grid.time(j + 1);
    try {
      loop.For(j).Advance(plant, t, t_next, u, x);
    } catch (const SolverError& error) {
      MarkNmpcDiverged(result, std::isfinite(error.time()) ? error.time() : t, error.what(),
                       RunStatus::kSolverFailure);
      break;
    }
    if (Diverges(x, u, resolved.divergence_bound, reason)) {
      MarkNmpcDiverged(result, t_next, reason);
      break;
    }
  }
  recorder.Finish();
  result.loop = loop.statistics();
  run.compute = SummarizeNmpcSolves(run.solves);
  return run;
}

}  // namespace lookahead
