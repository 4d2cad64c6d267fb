#pragma once
/// @file
/// Settings of a closed-loop run.

#include <optional>

#include "lookahead/integrators/integrator_config.h"

namespace lookahead {

/// The paper's loop integrator: forward Euler with dt = 0.01.
inline IntegratorConfig PaperLoopIntegratorConfig() {
  IntegratorConfig config;
  config.name = "euler";
  config.step_size = 0.01;
  return config;
}

/// A closed-loop run over [t_initial, t_final].
struct SimulationConfig {
  double t_initial = 0.0;
  double t_final = 10.0;  ///< > t_initial
  /// Recording step > 0: samples at t_initial + i output_step (computed, not accumulated), the
  /// last on t_final exactly (shortened when t_final is not on the grid).
  double output_step = 0.01;
  /// The loop integrator, independent of the lookahead one (paper: forward Euler, dt = 0.01).
  IntegratorConfig loop = PaperLoopIntegratorConfig();
  /// Sampled-data mode when set: the controller runs every sample_period seconds, u is held in
  /// between and only the plant is integrated (by the loop integrator). output_step must then be
  /// an integer multiple of sample_period.
  std::optional<double> sample_period;
  /// A state with |z|_inf above this (or a non-finite entry) stops the run as diverged; > 0.
  double divergence_bound = 1e100;
};

/// @throws std::invalid_argument naming the bad field and its value.
void ValidateSimulationConfig(const SimulationConfig& config);

}  // namespace lookahead
