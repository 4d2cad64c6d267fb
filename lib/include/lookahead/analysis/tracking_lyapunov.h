#pragma once
/// @file
/// Finite-time Lyapunov exponents of the simulated closed loop along its run, for any
/// reference: the QR method over the loop's own steps. With DPhi_j the Jacobian of step j
/// (TrackingLinearization::Step: the euler or rk4 loop step, or one sample of the sampled-data
/// loop) and Q_0 = I, each step in the window factors DPhi_j Q_{j-1} = Q_j R_j (Householder QR,
/// the signs made so that R_j has a positive diagonal) and
///
///     lambda_i = sum_j log R_j(i, i) / (b - a),
///
/// sorted largest first (1/s). lambda_1 > 0: nearby runs separate, tracking is lost; < 0: the
/// run attracts its neighbours. On an LTI plant the step Jacobian is constant, M, and lambda_1
/// tends to log rho(M) / dt as the window grows, within a transient term O(1 / (b - a)).
/// The trajectory is the loop's own (the linearisation's steps, equal to Simulate's to
/// rounding); it does not depend on the recording step.

#include <array>

#include "lookahead/core/types.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// The exponents of one window and how they were obtained.
struct TrackingLyapunovExponents {
  /// lambda_1 >= lambda_2 >= ... (n + k of them), 1/s, over [window_start, window_end].
  Vector exponents;
  double window_start = 0.0;  ///< a, s: the loop step at or after the requested start
  double window_end = 0.0;    ///< b, s: the last step reached (the requested end unless diverged)
  long long steps = 0;        ///< loop steps (or samples) inside the window
  double step = 0.0;          ///< the loop step dt or the sample period h, s
  /// The run left the divergence bound (|z|_inf > 1e12 or not finite) before the window's end:
  /// the exponents are those of the window up to window_end (empty when it ended before a).
  bool diverged = false;
  /// g's second derivatives were exact (TrackingLinearization::exact_second_derivatives).
  bool exact_second_derivatives = false;
};

/// The finite-time Lyapunov exponents of the case's loop over window = [a, b] (0 <= a < b <=
/// t_final; a and b are rounded to the loop's step grid from t = 0, z_0 = (x0, u0)).
/// @throws std::invalid_argument naming window[0] / window[1] (out of range, less than one
///   step) and what TrackingLinearization refuses (an adaptive loop integrator among them);
///   what the lookahead throws.
TrackingLyapunovExponents ComputeTrackingLyapunovExponents(const ClosedLoopCase& spec,
                                                           const std::array<double, 2>& window);

/// The QR exponents of a constant one-step Jacobian over `steps` steps of length dt (the LTI
/// reference of the tests, and of anyone checking a loop whose DPhi does not change).
/// @throws std::invalid_argument when jacobian is not square, steps < 1 or dt <= 0.
Vector ConstantStepLyapunovExponents(const MatrixConstRef& jacobian, long long steps, double dt);

}  // namespace lookahead
