#include "lookahead/analysis/platoon_steady_state.h"

#include <cmath>
#include <complex>

#include "lookahead/simulation/platoon_geometry.h"

namespace lookahead {

PlatoonSteadyState ComputePlatoonSteadyState(const PlatoonConfig& config) {
  using Complex = std::complex<double>;
  ValidatePlatoonConfig(config);
  const double R = config.circle_radius;
  const double h = config.sample_period();
  const double omega = config.leader_speed / R;
  const Complex z = std::polar(1.0, omega * h);
  const double gain = h * config.alpha / config.T;
  // p = H rho for rho_j = rho z^j (see the header).
  const Complex H = gain / ((z - 1.0) * (z - 1.0 + h * config.alpha) / h + gain);
  const bool ahead = config.preview == ControllerConfig::ReferencePreview::kAhead;
  // p + T u = p (1 + T (z - 1) / h) in steady state, since u_j = (p_{j+1} - p_j) / h.
  const double lead = ahead ? std::arg(1.0 + config.T * (z - 1.0) / h) : 0.0;
  PlatoonSteadyState s;
  s.radius = R * std::abs(H);
  s.radial_error = s.radius - R;
  s.angle_between = ChordAngle(R, config.spacing) - std::arg(H) - lead;
  s.spacing = 2.0 * s.radius * std::sin(0.5 * s.angle_between);
  s.spacing_error = s.spacing - config.spacing;
  s.leader_chord_speed = 2.0 * s.radius * std::sin(0.5 * std::abs(omega) * h) / h;
  s.leader_phase = std::arg(H) + (ahead ? omega * config.T : 0.0);
  return s;
}

}  // namespace lookahead
