#pragma once
/// @file
/// The steady state of the sampled-data platoon (paper Sec. III.C) in closed form, for an exact
/// lookahead and no speed limit.

#include "lookahead/simulation/platoon_config.h"

namespace lookahead {

/// Where the platoon settles when every lookahead is exact (g = p + T u, dg/du = T I: the
/// steered point obeys p' = u) and no speed limit binds. In complex notation with
/// omega = v / R, h the sample period and z = e^{i omega h}, a robot driven by a reference
/// rho_j = rho z^j settles at p_j = H rho z^j: from p_{j+1} = p_j + h u_j and
/// u_{j+1} = u_j + (h alpha / T)(rho_j - p_j - T u_j),
///   H = (h alpha / T) / ((z - 1)(z - 1 + h alpha) / h + h alpha / T).
/// The leader's reference is R e^{i omega (t + T)} (preview t+T) or R e^{i omega t}; a
/// follower's is its predecessor's point (times the lead 1 + T (z - 1) / h of p + T u with
/// preview t+T) projected onto the circle and turned back by the chord angle phi_d. So every
/// robot runs at radius R |H| and neighbours are sigma = phi_d - arg H - arg(lead) apart.
struct PlatoonSteadyState {
  double radius = 0.0;        ///< R |H|, every robot's distance from C
  double radial_error = 0.0;  ///< R |H| - R (signed)
  double angle_between = 0.0;  ///< sigma, the central angle between neighbours
  double spacing = 0.0;       ///< 2 R |H| sin(sigma / 2), the adjacent-pair distance
  double spacing_error = 0.0;  ///< spacing - d (signed)
  /// The leader's mean speed measured along the chords between samples:
  /// 2 R |H| sin(omega h / 2) / h (omega R |H| as h -> 0).
  double leader_chord_speed = 0.0;
  /// The leader's phase lag behind its circle point r_1(t), arg of the steady p_1 / r_1(t)
  /// taken negative when behind (rad).
  double leader_phase = 0.0;
};

/// Evaluates the closed form for `config` (its speed_limit and integrators are ignored).
/// @throws std::invalid_argument as ValidatePlatoonConfig.
PlatoonSteadyState ComputePlatoonSteadyState(const PlatoonConfig& config);

}  // namespace lookahead
