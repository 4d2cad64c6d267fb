#pragma once
/// @file
/// Settings of a closed-loop run.

#include <optional>

#include "lookahead/integrators/integrator_config.h"
#include "lookahead/simulation/measurement_noise.h"

namespace lookahead {

/// The loop step of a fixed-step loop whose config sets neither step_size nor step_count: the
/// paper's dt = 0.01.
inline constexpr double kDefaultLoopStep = 0.01;

/// The paper's loop integrator: forward Euler with dt = 0.01.
inline IntegratorConfig PaperLoopIntegratorConfig() {
  IntegratorConfig config;
  config.name = "euler";
  config.step_size = kDefaultLoopStep;
  return config;
}

/// Forward Euler with neither step_size nor step_count set, so that a caller may set either
/// one: the loop then takes steps of kDefaultLoopStep (the paper's), as
/// PaperLoopIntegratorConfig() does.
inline IntegratorConfig DefaultLoopIntegratorConfig() {
  IntegratorConfig config;
  config.name = "euler";
  return config;
}

/// A closed-loop run over [t_initial, t_final].
struct SimulationConfig {
  /// The run's start, s.
  double t_initial = 0.0;
  double t_final = 10.0;  ///< > t_initial
  /// Recording step > 0: samples at t_initial + i output_step (computed, not accumulated), the
  /// last on t_final exactly (shortened when t_final is not on the grid).
  double output_step = 0.01;
  /// The loop integrator, independent of the lookahead one (default forward Euler, dt = 0.01).
  /// A fixed-step loop takes step_size, or step_count steps per recording interval, or, with
  /// neither set, steps of kDefaultLoopStep. In plain mode a loop step_size h that does not
  /// divide output_step moves the recording step to the nearest whole multiple of h (at least
  /// h), so the loop always takes the steps asked for (see ResolveSimulationConfig).
  IntegratorConfig loop = DefaultLoopIntegratorConfig();
  /// Sampled-data mode when set: the controller runs every sample_period seconds, u is held in
  /// between and only the plant is integrated (by the loop integrator). output_step must then be
  /// an integer multiple of sample_period.
  std::optional<double> sample_period;
  /// A state with |z|_inf above this (or a non-finite entry) stops the run as diverged; > 0.
  double divergence_bound = 1e100;

  // Imperfections of the loop for robustness experiments; all off by default, and then the
  // run is bit for bit the run without them.

  /// Sampled-data mode only: noise added to the state the controller samples at each t_j (the
  /// plant, the output and the recording keep the true state). Sample j draws the noise of
  /// counter j (MeasurementNoise).
  MeasurementNoise measurement_noise;
  /// Sampled-data mode only: the plant is driven over [t_j, t_{j+1}] by the controller's input
  /// of sample j - d, d = input_delay_samples (u0 before the start), a transport delay of
  /// d sample periods; 0 <= d <= kMaxInputDelaySamples. The recorded input is the controller's.
  int input_delay_samples = 0;
  /// Simulate refuses a plant other than the controller's model (the plant its predictor was
  /// built with) unless this is set: model mismatch, the plant simulated differs from the
  /// plant predicted. Their dimensions must still agree.
  bool allow_model_mismatch = false;
};

/// The largest input_delay_samples (a delay is a few loop steps; the buffer holds d + 1 inputs).
inline constexpr int kMaxInputDelaySamples = 1000000;

/// @throws std::invalid_argument naming the bad field and its value, also when the run would
///   need more than kMaxLoopStepsPerInterval loop steps per recording (or sample) interval or
///   more than kMaxRecordedSamples samples.
void ValidateSimulationConfig(const SimulationConfig& config);

/// Loop steps per recording interval at most (a fixed-step integrator counts them in an int).
inline constexpr double kMaxLoopStepsPerInterval = 2147483647.0;
/// Recorded samples at most (each holds the state, input, output, reference and rate).
inline constexpr double kMaxRecordedSamples = 1e8;

/// The settings Simulate runs: `config` with a fixed-step loop's default step made explicit
/// (step_size = kDefaultLoopStep when neither step_size nor step_count is set) and, in plain mode
/// with a loop step_size h, output_step = m h for the integer m >= 1 nearest output_step / h
/// (unchanged when output_step already is a multiple of h to rounding, 64 eps).
/// @throws std::invalid_argument as ValidateSimulationConfig.
SimulationConfig ResolveSimulationConfig(const SimulationConfig& config);

}  // namespace lookahead
