#pragma once
/// @file
/// The NMPC as a sampled-data controller in the closed loop: solve at each sample, hold the
/// input over the sample period, integrate the plant.

#include <vector>

#include "lookahead/control/reference.h"
#include "lookahead/nmpc/nmpc_compute_statistics.h"
#include "lookahead/nmpc/nmpc_controller.h"
#include "lookahead/simulation/simulation_config.h"
#include "lookahead/simulation/simulation_result.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// A closed-loop run of the NMPC and its compute per control step.
struct NmpcSimulationResult {
  /// The trajectory on the recording grid (SimulationResult's layout): the input of a sample
  /// is the one applied from it on; input_rates and reciprocal_conditions are NaN (the NMPC
  /// has neither); lookahead counts nothing (the NMPC's integrator is inside the solver).
  SimulationResult trajectory;
  std::vector<NmpcSolveRecord> solves;  ///< one per sample t_j, in order
  /// The statistics of `solves` (SummarizeNmpcSolves): CPU percentiles, iterations, failures.
  NmpcComputeStatistics compute;
};

/// Runs the loop of SimulationConfig's sampled-data mode with the NMPC: at t_j = t_initial +
/// j h, u_j = controller.Solve(t_j, x_j, u_{j-1}) (u_{-1} = u0; a failed solve holds u_{j-1}),
/// then the loop integrator advances the plant over [t_j, t_{j+1}] with u_j held. Every m-th
/// sample is recorded (m = output_step / h) and the last one. A non-finite state, |x|_inf or
/// |u|_inf above divergence_bound, or a SolverError of the loop integrator stops the run as
/// diverged (Simulate's rule).
/// @param plant the plant integrated: the controller's model (checked by address) unless
///   config.allow_model_mismatch is set (then of the same dimensions).
/// @param controller the NMPC, Reset first (the run's first solve starts cold), then solved at
///   every sample t_j including the last (its input is recorded at t_final).
/// @param reference the reference recorded with the trajectory: the controller's own (checked
///   by address).
/// @param x0 the state at t_initial, size n, finite.
/// @param u0 u_{-1}, the input held before t_initial, size k, finite: the first solve's
///   previous input, kept when that solve fails.
/// @param config t_initial, t_final, output_step, the loop integrator and divergence_bound;
///   sample_period must be set and equal the controller's (to 64 eps relative).
/// @throws std::invalid_argument on a bad config (ValidateSimulationConfig), no sample_period
///   or one other than the controller's, measurement noise or input delay (not supported
///   here), a reference other than the controller's, x0 or u0 of the wrong size or not finite.
NmpcSimulationResult SimulateNmpc(const Plant& plant, NmpcController& controller,
                                  const Reference& reference, const VectorConstRef& x0,
                                  const VectorConstRef& u0, const SimulationConfig& config);

}  // namespace lookahead
