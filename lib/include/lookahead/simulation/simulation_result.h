#pragma once
/// @file
/// What a closed-loop run records.

#include <exception>
#include <string>
#include <vector>

#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_statistics.h"

namespace lookahead {

/// How a run ended: to its end, or stopped early and why (beside divergence_reason's text, so a
/// sweep or a script tells an unstable loop from a failed solve without parsing it).
enum class RunStatus {
  kCompleted,         ///< ran to t_final
  kDiverged,          ///< a non-finite state or one above the divergence bound: the loop's own
  kSolverFailure,     ///< an integrator failed (SolverError: CVODES, odeint, reference-mp)
  kSingularJacobian,  ///< dg/du singular or too ill-conditioned to invert (SingularJacobianError)
  kInterrupted,       ///< stopped by the interruption check (InterruptedError, e.g. Ctrl-C)
};

/// "completed", "diverged", "solver_failure", "singular_jacobian", "interrupted".
std::string RunStatusName(RunStatus status);

/// The status of a run an exception ended: SolverError -> kSolverFailure (kDiverged for its
/// NON_FINITE_STATE: the state left the floating-point range, the loop diverged),
/// SingularJacobianError -> kSingularJacobian, InterruptedError -> kInterrupted (Simulate lets
/// it through; a caller that keeps the partial run records this), anything else kDiverged.
RunStatus RunStatusOfError(const std::exception& error);

/// Samples on the output grid; row i of each matrix belongs to time[i].
struct SimulationResult {
  double t_initial = 0.0;  ///< the configured run interval (samples may stop early)
  /// The configured end, s.
  double t_final = 0.0;
  /// The recording step that ran (ResolveSimulationConfig: a multiple of a fixed loop step).
  double output_step = 0.0;
  /// The fixed loop step that ran, NaN for a step count or an adaptive loop.
  double loop_step_size = 0.0;
  /// The sample times.
  std::vector<double> time;
  Matrix states;       ///< samples x n
  Matrix inputs;       ///< samples x k
  Matrix outputs;      ///< samples x p, y = h(x)
  Matrix references;   ///< samples x k, r(t) at the sample time (not the preview r(t + T))
  /// samples x k: u' = InputRate(t, x, u) at the sample (plain mode: from the loop's own
  /// evaluation at the interval's start, the first stage of every scheme shipped, so no extra
  /// lookahead except at the last sample; sampled-data mode: the rate the controller used).
  /// NaN where it could not be evaluated (the last sample before a failure).
  Matrix input_rates;
  /// samples: the controller's reciprocal condition number of dg/du at the evaluation that gave
  /// the sample's input rate (NewtonFlowController::last_reciprocal_condition; NaN where none).
  Vector reciprocal_conditions;
  /// The run stopped early: a non-finite state, the divergence bound, or an error caught.
  bool diverged = false;
  /// The time at which the run stopped (NaN when it did not diverge).
  double divergence_time = 0.0;
  /// Why: "non-finite state", "|z|_inf = ... above divergence_bound = ...", or the message of
  /// the SolverError / SingularJacobianError caught. Empty when not diverged.
  std::string divergence_reason;
  /// How the run ended (kCompleted unless diverged; a stopped run says why).
  RunStatus status = RunStatus::kCompleted;
  IntegratorStatistics loop;       ///< the loop integrator's counters
  IntegratorStatistics lookahead;  ///< the predictor's lookahead integrator's counters

  /// The number of samples.
  std::size_t sample_count() const { return time.size(); }
};

}  // namespace lookahead
