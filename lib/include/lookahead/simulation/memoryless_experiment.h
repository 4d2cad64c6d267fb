#pragma once
/// @file
/// The two experiments of paper Sec. II.A on any MemorylessPlant y = g(u): the discrete
/// Newton-Raphson integrator on a constant target (Eqs. 1-2: does it converge quadratically?)
/// and the continuous flow u' = alpha (dg/du)^{-1} (r(t) - g(u)) (Eqs. 4, 9) integrated by a
/// loop integrator, with the tracking error against Proposition 1's bound sup |r'| / alpha
/// (Eq. 10). The memoryless study runs them on its three plants.

#include <optional>
#include <string>
#include <vector>

#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/reference.h"
#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_statistics.h"
#include "lookahead/simulation/simulation_config.h"
#include "lookahead/simulation/simulation_result.h"
#include "lookahead/systems/memoryless_plant.h"

namespace lookahead {

/// The iterates of the discrete Newton-Raphson integrator and how they converge.
struct NewtonRaphsonRun {
  std::vector<Vector> iterates;   ///< u_0, ..., u_N
  std::vector<double> residuals;  ///< |r - g(u_n)| (2-norm), n = 0..N
  Vector final_input;             ///< u_N
  /// log(e_{n+1} / e_n) / log(e_n / e_{n-1}) at the last n whose three residuals are clean
  /// (e_{n+1} > order_floor |r|, e_n < e_{n-1}, e_n < 0.1 |r|); NaN when there is none.
  double observed_order = 0.0;
  /// The first n with residual <= tolerance |r|; -1 when none is.
  int iterations_to_tolerance = -1;
};

/// Runs NewtonRaphsonIterates from u0 towards the constant target r for `iterations` updates.
/// @param tolerance relative residual for iterations_to_tolerance (default 1e-12).
/// @param order_floor relative residual above which a residual counts as clean for the order
///   (default 1e-13: the residual of a double u near the root is ~eps |r| times the condition).
/// @throws as NewtonRaphsonIterates (std::invalid_argument on sizes, iterations < 0;
///   SingularJacobianError); std::invalid_argument naming tolerance / order_floor when < 0.
/// @param plant g and dg/du.
/// @param target the constant r, size k.
/// @param u0 the start u_0, size k.
/// @param iterations the number N >= 0 of updates.
NewtonRaphsonRun RunNewtonRaphson(const MemorylessPlant& plant, const VectorConstRef& target,
                                  const VectorConstRef& u0, int iterations,
                                  double tolerance = 1e-12, double order_floor = 1e-13);

/// Settings of the continuous flow experiment. Defaults: the paper's Euler loop, dt = 0.01.
struct MemorylessFlowSettings {
  GainSchedule gain;                                    ///< alpha (constant 1 by default)
  IntegratorConfig loop = PaperLoopIntegratorConfig();  ///< a fixed step must be <= output_step
  double t_final = 10.0;                                ///< > 0
  double output_step = 0.01;                            ///< recording step, > 0, <= t_final
  /// Start of the window of limsup_error and mean_abs_error, in [0, t_final]; empty: the last
  /// third, 2 t_final / 3.
  std::optional<double> window_start;
  Vector u0;  ///< empty: zero of size k
  /// sup_t |r'(t)| when the caller knows it (e.g. |amplitude| omega of a sinusoid), >= 0: gives
  /// the bound sup |r'| / alpha of Proposition 1.
  std::optional<double> sup_reference_rate;
};

/// @throws std::invalid_argument naming the field (t_final, output_step, window_start,
///   loop.step_size, sup_reference_rate, loop settings).
void ValidateMemorylessFlowSettings(const MemorylessFlowSettings& settings);

/// The recorded flow and its metrics.
struct MemorylessFlowRun {
  std::vector<double> time;                   ///< output samples t_i = i output_step
  /// Samples x k each: the inputs u, outputs y = g(u), references r and rates u'.
  ///@{
  Matrix inputs, outputs, references, rates;  ///< samples x k: u, y = g(u), r, u'
  ///@}
  std::vector<double> error;                  ///< |r - y| (2-norm) per sample
  /// The window's start used (MemorylessFlowSettings::window_start or 2 t_final / 3).
  double window_start = 0.0;
  double limsup_error = 0.0;    ///< max |r - y| over [window_start, t_final]; NaN if diverged
  double mean_abs_error = 0.0;  ///< mean |r - y| over the samples there; NaN if diverged
  /// sup |r'| / final alpha (Eq. 10) when sup_reference_rate is given, else NaN.
  double bound = 0.0;
  bool bound_holds = false;     ///< not diverged and limsup_error <= bound
  /// max over the samples of |y|_inf.
  double max_abs_output = 0.0;
  /// max over the samples of |u|_inf.
  double peak_abs_input = 0.0;
  double peak_abs_input_rate = 0.0;  ///< over the finite rates
  /// y at the last sample.
  Vector final_output;
  bool diverged = false;        ///< a SolverError or SingularJacobianError stopped the run
  /// How the run ended, as the tracking runs say it (RunStatusOfError of the error that
  /// stopped it: kSolverFailure or kSingularJacobian, kDiverged for a non-finite state).
  RunStatus status = RunStatus::kCompleted;
  double divergence_time = 0.0; ///< NaN when not diverged
  /// The message of the error that stopped the run; empty when not diverged.
  std::string divergence_reason;
  /// The loop integrator's counters.
  IntegratorStatistics loop;
};

/// Integrates the flow from u0 over [0, t_final] with the loop integrator, recording every
/// output_step; a solver failure or a singular dg/du ends the run as `diverged` (the samples up
/// to it are kept), never a throw.
/// @param plant, reference referenced during the call only.
/// @throws std::invalid_argument on bad settings (ValidateMemorylessFlowSettings), a reference
///   or u0 of a dimension other than k.
/// @param settings gain, loop integrator, run length, recording step and window
/// (ValidateMemorylessFlowSettings).
MemorylessFlowRun RunMemorylessFlow(const MemorylessPlant& plant, const Reference& reference,
                                    const MemorylessFlowSettings& settings);

}  // namespace lookahead
