#pragma once
/// @file
/// The pendulum_sine case of the performance study (paper Fig. 5, T = 0.15, alpha = 20) run two
/// ways: through the toolkit (Predictor + NewtonFlowController + Simulate) and as one hand-fused
/// function on plain doubles doing the same arithmetic, the baseline the toolkit is timed
/// against.

#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "lookahead/simulation/simulation_result.h"

namespace lookahead {

/// x1' = x2, x2' = a sin x1 - b x2 + u, y = x1, r(t) = r_offset + r_amplitude sin(omega t),
/// u' = alpha (r(t + T) - g(u)) / (dg/du); forward Euler loop with step dt from z = 0 to
/// t_final; the lookahead takes lookahead_steps fixed steps over [t, t + T] (Euler or RK4) and
/// dg/du is the exact derivative of that discrete map.
struct PendulumSineBenchmarkCase {
  double a = 1.0;
  double b = 0.2;
  double T = 0.15;
  double alpha = 20.0;
  double dt = 0.01;
  double t_final = 35.0;
  int lookahead_steps = 100;
  double r_offset = std::numbers::pi / 6.0;
  double r_amplitude = std::numbers::pi / 8.0;
  double omega = 1.0;
  /// "euler" or "rk4".
  std::string lookahead = "euler";

  /// The number of loop steps, round(t_final / dt).
  int LoopSteps() const;
};

/// The hand-fused baseline: one function, plain doubles, no abstractions. Returns the final
/// z = (x1, x2, u). When trajectory is not null it receives z at every loop step, 3 values per
/// time i dt, i = 0..LoopSteps() (the timed path passes null and records nothing).
/// @throws std::invalid_argument when lookahead is neither "euler" nor "rk4".
std::array<double, 3> RunFusedPendulumSine(const PendulumSineBenchmarkCase& c,
                                           std::vector<double>* trajectory = nullptr);

/// The same case through the library, the path a user takes: InvertedPendulumPlant,
/// SinusoidReference, Predictor (integrator derivative method), NewtonFlowController with a
/// constant gain, Simulate with the Euler loop (step count t_final / dt). output_step is the
/// recording step: c.dt records every loop step, c.t_final records the two ends only (the
/// cheapest: one extra lookahead at each recorded sample).
SimulationResult RunToolkitPendulumSine(const PendulumSineBenchmarkCase& c, double output_step);

}  // namespace lookahead
