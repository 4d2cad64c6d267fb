#pragma once
/// @file
/// Floquet multipliers of the closed loop along a periodic reference. With r(t) of period P
/// (FindReferencePeriod: sinusoids and sums of sinusoids with a common period) and a constant
/// gain, the loop z = (x, u) is P-periodic in t, and its period map Phi_P: z(0) -> z(P) has a
/// fixed point on a periodic steady state. Shooting: from the state after a settling run of
/// `settling_periods` periods from (x0, u0) (or from (x0, u0) itself when that run diverges),
/// Newton on Phi_P(z) - z = 0 with the monodromy M = dPhi_P/dz:
///
///     z <- z - (M - I)^{-1} (Phi_P(z) - z),
///
/// until |Phi_P(z) - z|_inf <= tolerance max(1, |z|_inf). The multipliers are the eigenvalues
/// of M at the orbit, sorted by modulus, largest first: all inside the unit circle, the orbit
/// attracts its neighbours (tracking holds); one outside, it repels them. log |mu_1| / P is the
/// largest Lyapunov exponent of a run that settles on the orbit.
///
/// Which loop (FloquetLoop):
/// - kCaseLoop, the case's own loop: a fixed-step loop (euler, rk4, odeint-rk4) gives
///   M = DPhi_{N-1} ... DPhi_0, the product of its step Jacobians over the period (P must be
///   N dt: TrackingLinearization::Step); sampled-data mode the product of the one-sample
///   Jacobians (P = N h); an adaptive loop is the continuous loop below, integrated by the
///   loop's own integrator and tolerances;
/// - kContinuous: z' = F(t, z) with the variational equation M' = DF(t, z) M, M(0) = I
///   (TrackingLinearization::Rate), integrated by FloquetOptions::continuous_integrator
///   whatever the case's loop integrator.
/// P not an integer number of loop steps (or samples) to 1e-9 relative is refused by name.
/// Refused also: a reference with no period, a time-varying gain, a continuous loop in
/// sampled-data mode, and what TrackingLinearization refuses.

#include <string>

#include "lookahead/analysis/spectral.h"
#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// The loop whose period map is analysed (see the file's description).
enum class FloquetLoop {
  kCaseLoop,    ///< the case's own loop (step product, sample product or continuous)
  kContinuous,  ///< z' = F(t, z) and its variational equation
};

/// "loop" or "continuous".
const char* FloquetLoopName(FloquetLoop loop);

/// Settings of ComputeFloquetMultipliers.
struct FloquetOptions {
  FloquetLoop loop = FloquetLoop::kCaseLoop;  ///< which loop
  int settling_periods = 4;   ///< periods simulated from (x0, u0) before Newton, >= 0
  int max_iterations = 20;    ///< Newton updates at most, >= 1
  double tolerance = 1e-9;    ///< relative residual |Phi_P(z) - z|_inf / max(1, |z|_inf), > 0
  /// The integrator of the continuous loop under kContinuous (adaptive; tolerances tight
  /// enough for the residual above). Its max_steps (20000 per period) bounds the work on a
  /// run that leaves the orbit: a period that needs more counts as diverged (a diverging
  /// settling run on the Fig. 5 pendulum at alpha = 1 otherwise takes minutes).
  IntegratorConfig continuous_integrator = {"odeint-dopri5", std::nullopt, std::nullopt, 1e-11,
                                            1e-13, 20000, true};
};

/// The periodic steady state and its multipliers.
struct FloquetMultipliers {
  double period = 0.0;  ///< P, s
  /// "continuous", "euler", "rk4", "odeint-rk4" or "sampled": the loop analysed.
  std::string loop;
  long long steps_per_period = 0;  ///< N = P / step (0 for the continuous loop)
  double step = 0.0;               ///< the loop step or sample period (0 when continuous)
  bool settled = false;      ///< the settling run stayed bounded (Newton started from its end)
  bool orbit_found = false;  ///< Newton's residual reached the tolerance
  int iterations = 0;        ///< Newton updates taken
  double residual = 0.0;     ///< |Phi_P(z) - z|_inf / max(1, |z|_inf) at the last z (inf: failed)
  Vector orbit_state;        ///< z = (x, u) on the orbit at t = 0 (mod P): the last Newton iterate
  Matrix monodromy;          ///< M = dPhi_P/dz at orbit_state (empty when the map failed)
  ComplexVector multipliers;  ///< eigenvalues of M, largest modulus first (empty when failed)
  Vector moduli;              ///< |multipliers|
  bool exact_second_derivatives = false;  ///< TrackingLinearization::exact_second_derivatives
};

/// The Floquet multipliers of the case's loop along its periodic reference (see the file's
/// description).
/// @param spec the case; its reference must be periodic and its gain constant.
/// @param options which loop, settling, Newton's limits.
/// @throws std::invalid_argument naming "reference" (no period), "gain" (time-varying),
///   "period" (not an integer number of the named loop step or sample period), "loop"
///   (kContinuous in sampled-data mode), an option out of range, and what
///   TrackingLinearization refuses; what the lookahead throws at the orbit.
FloquetMultipliers ComputeFloquetMultipliers(const ClosedLoopCase& spec,
                                             const FloquetOptions& options = {});

/// Everything ComputeFloquetMultipliers refuses, checked without running the loop (a program
/// calls it before it writes anything).
/// @param spec the case, as for ComputeFloquetMultipliers.
/// @param options the options, as for ComputeFloquetMultipliers.
/// @throws as ComputeFloquetMultipliers, for its refusals.
void CheckFloquetCase(const ClosedLoopCase& spec, const FloquetOptions& options = {});

}  // namespace lookahead
