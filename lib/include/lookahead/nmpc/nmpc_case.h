#pragma once
/// @file
/// A tracking case run with the NMPC instead of the Newton-flow controller: the case's plant,
/// reference, lookahead integrator (the shooting intervals), loop and simulation, and the
/// NMPC's options; the run, its tracking metrics and its compute per step out.

#include <nlohmann/json.hpp>

#include "lookahead/nmpc/nmpc_closed_loop.h"
#include "lookahead/nmpc/nmpc_options.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// A case after it ran with the NMPC (RunNmpcCase).
struct NmpcCaseRun {
  /// The case as it was run (its Newton-flow settings unread).
  ClosedLoopCase spec;
  /// The NMPC options it was run with.
  NmpcOptions options;
  /// The closed-loop run: the trajectory, one record per solve and their statistics.
  NmpcSimulationResult run;
  TrackingMetrics metrics;  ///< ComputeMetrics over spec.error_window
  double input_limit_violation = 0.0;  ///< the largest excess of u over the options' box
  /// Wall time of RunNmpcCase, s: the controller's construction (IPOPT's set-up), the run and
  /// the metrics.
  double wall_seconds = 0.0;
};

/// Runs SimulateNmpc with an NmpcController on spec.plant (spec.model as the controller's
/// model when set), spec.reference, spec.predictor.lookahead per sample period, and
/// SimulationConfigOf(spec). The NR settings of spec (T, alpha, law, ...) are not read.
/// @throws std::invalid_argument when spec has no sample_period, and as NmpcController and
///   SimulateNmpc.
NmpcCaseRun RunNmpcCase(const ClosedLoopCase& spec, const NmpcOptions& options);

/// {"label", "params": {controller "nmpc", plant, reference, nmpc {...}, loop_integrator,
/// lookahead_integrator, sample_period, t_final}, "metrics": {error_integral, error_window,
/// mean_abs_error, max_abs_output, final_output, peak_abs_input, input_limit_violation,
/// diverged, divergence_time, divergence_reason, compute {solves, median_cpu_us, p95_cpu_us,
/// p99_cpu_us, max_cpu_us, mean_iterations, max_iterations, failures, budget_exceeded,
/// iteration_limited, statuses}}}.
nlohmann::json NmpcCaseRunToJson(const NmpcCaseRun& run);

/// The run as a ClosedLoopCaseRun (spec, trajectory, metrics) for the case CSV and figures.
ClosedLoopCaseRun AsClosedLoopCaseRun(const NmpcCaseRun& run);

}  // namespace lookahead
