#pragma once
/// @file
/// A tracking NMPC for any Plant: the multiple-shooting problem of NmpcOptions solved by IPOPT
/// at each sample, warm-started from the previous solution shifted by one interval.

#include <memory>
#include <string>

#include "lookahead/control/reference.h"
#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/nmpc/nmpc_options.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// What one solve did. A solve that fails (any IPOPT status but Solve_Succeeded and
/// Solved_To_Acceptable_Level, and Maximum_Iterations_Exceeded unless
/// NmpcOptions::accept_iteration_limit) or exceeds its time budget applies no new input:
/// `input` is then the previous input, held.
struct NmpcSolveReport {
  Vector input;                ///< u_0 to apply over [t_0, t_0 + h] (size k)
  bool applied = false;        ///< true when input is the solve's u_0, false when held
  /// IPOPT stopped at NmpcOptions::time_budget, or the solve took more CPU than it (by this
  /// thread's clock; IPOPT checks between iterations on a coarser clock): not applied.
  bool budget_exceeded = false;
  bool iteration_limited = false;  ///< stopped at max_iterations, iterate applied
  std::string status;          ///< IPOPT's return status, e.g. "Solve_Succeeded"
  int status_code = 0;         ///< its numeric value (Ipopt::ApplicationReturnStatus)
  int iterations = 0;          ///< IPOPT iterations of this solve
  double objective = 0.0;      ///< the cost at the returned point (NaN when none)
  double cpu_seconds = 0.0;    ///< this thread's CPU time in Solve, set-up to IPOPT's return
};

/// Holds references to plant and reference (both must outlive it) and an IPOPT application
/// (its own options, quiet). Move-only, not thread-safe: one controller per thread.
class NmpcController {
 public:
  /// Builds the MultipleShootingProblem and an initialised IPOPT application with the options'
  /// tol, max_iter, max_cpu_time (the time budget) and hessian (IPOPT's exact Hessian, which is
  /// then the problem's Gauss-Newton one, or its L-BFGS), and the box as hard bounds (no bound
  /// relaxation).
  /// @param plant the controller's model, predicted over the horizon; referenced, not copied:
  ///   it must outlive the controller.
  /// @param reference r, dimension p (the plant's output dimension), tracked at the samples of
  ///   the horizon; referenced, not copied: it must outlive the controller.
  /// @param interval_integrator the lookahead integrator, a fixed-step scheme, advancing each
  ///   interval [t_i, t_i + sample_period] (its step_size or step_count per interval).
  /// @param sample_period h, s, finite and > 0: the shooting interval, and the sample period of
  ///   the loop the controller runs in (SimulateNmpc requires the same).
  /// @param options horizon, weights, box and IPOPT settings (copied).
  /// @throws std::invalid_argument as MultipleShootingProblem and ValidateNmpcOptions.
  /// @throws std::runtime_error when IPOPT fails to initialise.
  NmpcController(const Plant& plant, const Reference& reference,
                 const IntegratorConfig& interval_integrator, double sample_period,
                 const NmpcOptions& options);
  ~NmpcController();
  /// Takes over the problem, the IPOPT application and the warm start; the moved-from
  /// controller may only be destroyed or assigned to.
  NmpcController(NmpcController&&) noexcept;
  /// Moves as the move constructor; the target's own problem and IPOPT application are
  /// destroyed.
  NmpcController& operator=(NmpcController&&) noexcept;

  /// Solves the problem from x(t) with u_{-1} = previous_input (the input held before t) and
  /// returns the report (valid until the next Solve).
  /// @throws std::invalid_argument on x or previous_input of the wrong size or not finite.
  const NmpcSolveReport& Solve(double t, const VectorConstRef& x,
                               const VectorConstRef& previous_input);

  /// Forgets the previous solution: the next Solve starts cold (MultipleShootingProblem's
  /// initial guess).
  void Reset();

  /// The plant model it predicts (the one given to the constructor).
  const Plant& plant() const;
  /// The reference it tracks (the one given to the constructor).
  const Reference& reference() const;
  /// The options it was built with.
  const NmpcOptions& options() const;
  /// h, the shooting interval and sample period, s (> 0).
  double sample_period() const;
  /// The last solution w (MultipleShootingProblem's layout); empty before the first Solve.
  const Vector& last_solution() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lookahead
