#pragma once
/// @file
/// Runs the closed loop of plant and Newton-flow controller and records it.

#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/reference.h"
#include "lookahead/simulation/simulation_config.h"
#include "lookahead/simulation/simulation_result.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// Simulates z = (x, u) from (x0, u0) at config.t_initial to config.t_final, with the settings
/// of ResolveSimulationConfig(config) (recorded in result.output_step, result.loop_step_size):
/// a fixed loop step longer than output_step, or one that does not divide it, is taken as
/// asked and the recording step becomes a whole multiple of it.
///
/// Plain mode: the loop integrator advances z' = F(t, z) (ClosedLoopSystem) over each output
/// interval [t_i, t_{i+1}], taking its own steps inside. A fixed-step loop given a step_size dt
/// takes m = interval / dt steps of (t_{i+1} - t_i) / m per interval (m rounded to the nearest
/// integer when the quotient is one to 64 eps, else its ceiling), so rounding in the interval
/// ends never adds a sliver step; the steps are dt exactly when the interval is a multiple of dt.
/// Sampled-data mode (config.sample_period = h): at t_j = t_initial + j h,
/// u'_j = InputRate(t_j, x_j, u_j); the loop integrator advances the plant over [t_j, t_{j+1}]
/// with u_j held (same step rule per sample interval); u_{j+1} = u_j + (t_{j+1} - t_j) u'_j. Every m-th sample is recorded,
/// m = output_step / h (an integer), and the last one. With h equal to a forward-Euler loop
/// step this is the plain Euler loop.
///
/// After each interval the state is checked: a non-finite entry or |z|_inf > divergence_bound
/// stops the run with diverged = true and divergence_time = the interval's end (that state is
/// not recorded). A SolverError or SingularJacobianError raised inside the loop is not
/// rethrown: the run stops as diverged at the error's time (the interval's start for a solver
/// error reported without one) with the message in divergence_reason, so parameter sweeps never
/// crash on an unstable case.
///
/// Lookahead statistics are reset at the start and copied into the result.
///
/// Interruption: each interval polls the interruption check installed on the calling thread
/// (interruption.h); when it asks to stop, InterruptedError "Simulate: interrupted at t = ..."
/// propagates (never caught as a divergence; no result is returned).
///
/// Sampled-data mode also takes the loop imperfections of SimulationConfig: measurement noise
/// on the state the controller samples, and an input delay of whole sample periods.
///
/// @param plant the plant integrated: the one the controller's predictor was built with
///   (checked by address), so that the plant integrated is the plant predicted, unless
///   config.allow_model_mismatch is set (model mismatch; the dimensions must agree).
/// @param reference must be the one the controller was built with (checked by address).
/// @throws std::invalid_argument on a bad config (ValidateSimulationConfig), x0 or u0 of the
///   wrong size or not finite, or a plant / reference other than the controller's;
///   InterruptedError when the installed interruption check asks to stop.
/// @param controller the Newton-flow controller, the u' of the loop.
/// @param x0 the initial state, size n.
/// @param u0 the initial input, size k.
/// @param config the run interval, recording step, loop integrator and the sampled-data settings.
SimulationResult Simulate(const Plant& plant, NewtonFlowController& controller,
                          const Reference& reference, const VectorConstRef& x0,
                          const VectorConstRef& u0, const SimulationConfig& config);

}  // namespace lookahead
