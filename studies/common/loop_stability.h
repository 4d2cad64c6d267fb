#pragma once
/// @file
/// Stability measures of a simulated closed loop: the Jacobian of one step of the discrete
/// loop map z_{n+1} = Phi(z_n), z = (x, u), its spectral radius, and the growth rate of an
/// oscillation envelope fitted to a recorded signal.

#include <optional>
#include <vector>

#include "common/closed_loop_case.h"
#include "lookahead/core/types.h"

namespace lookahead {

/// The Jacobian dPhi/dz of one loop step Phi: z(t) -> z(t + dt) of the case's closed loop (its
/// loop integrator on ClosedLoopSystem, the case's predictor and controller), at (t, z), by
/// central differences with step `step` in each coordinate. For an LTI plant with a fixed-step
/// loop and lookahead, a constant alpha and a constant reference, Phi is affine, so the result
/// is exact up to rounding for any step.
/// @param z the point (size n + k). @throws std::invalid_argument when the case's loop
///   integrator is not fixed-step (a step has no fixed size then), or on a bad case.
Matrix LoopStepJacobianByDifferences(const ClosedLoopCase& spec, double t, const Vector& z,
                                     double step = 1.0);

/// The same Jacobian for a forward Euler loop from the predictor's Jacobians at (t, x, u):
/// I + dt [[df/dx, df/du], [-alpha (dg/du)^{-1} dg/dx, -alpha I]] (exact for an LTI plant, whose
/// dg/du does not depend on u; alpha the value at t).
/// @throws std::invalid_argument unless the loop integrator is euler with a step_size.
Matrix EulerLoopStepJacobian(const ClosedLoopCase& spec, double t, const Vector& z);

/// The largest |eigenvalue| of a square matrix.
double SpectralRadius(const Matrix& matrix);

/// Growth rate sigma of an oscillation envelope: the least-squares slope of log|v| at the local
/// maxima of |v| (samples with |v_i| > |v_{i-1}| and |v_i| >= |v_{i+1}|) against their times,
/// over t >= t_start. Positive: growing, negative: decaying (|v| ~ e^{sigma t}). Empty when
/// fewer than three peaks fall in the window or a peak is not finite and positive.
std::optional<double> EnvelopeGrowthRate(const std::vector<double>& time,
                                         const std::vector<double>& values, double t_start);

}  // namespace lookahead
