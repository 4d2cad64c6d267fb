#pragma once
/// @file
/// The Jacobian of one step of the simulated closed loop at an equilibrium z*. A one-step loop
/// scheme applied to z' = F(z) has every stage at z* when it starts there, so the Jacobian of
/// its step map is its stability function evaluated at dt J, J = DF(z*):
///   forward Euler  R(Z) = I + Z,
///   classical RK4  R(Z) = I + Z + Z^2/2 + Z^3/6 + Z^4/24.
/// The lookahead computation inside F is part of J (closed_loop_jacobian.h). For LTI plants the
/// step map is affine, so R(dt J) is its exact Jacobian everywhere.

#include <complex>
#include <string>

#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_registry.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/closed_loop_system.h"

namespace lookahead {

/// The scheme of a loop integrator, its registry entry's loop_scheme (IntegratorRegistry):
/// euler -> kEuler, rk4 and odeint-rk4 -> kRungeKutta4, the adaptive ones -> kContinuous
/// (their step follows a tolerance, so the continuous analysis is the one that applies, up to
/// that tolerance).
/// @throws std::invalid_argument for a name not in IntegratorNames().
LoopScheme LoopSchemeForIntegrator(const std::string& integrator_name);

/// A loop scheme with its step: the discretisation whose stability is analysed.
struct LoopDiscretization {
  /// The loop's scheme (forward Euler by default, the paper's loop).
  LoopScheme scheme = LoopScheme::kEuler;
  double dt = 0.01;  ///< > 0; ignored for kContinuous
};

/// R(z) of the scheme at a complex z = dt lambda (exp(z) for kContinuous).
std::complex<double> StabilityFunction(LoopScheme scheme, std::complex<double> z);

/// R(dt J) (n x n), the Jacobian of one loop step at the equilibrium.
/// @throws std::invalid_argument for kContinuous (the flow has no step; use the eigenvalues of
///   J), dt <= 0, or a J that is not square.
Matrix DiscreteStepJacobian(const LoopDiscretization& loop, const MatrixConstRef& jacobian);

/// The Jacobian of one actual loop step z -> Phi(z) over [t, t + dt] (integrator.Advance on
/// `system`), by central differences with step h_j = relative_step max(1, |z_j|). For an
/// affine step map (LTI plant) the result is exact up to rounding, about eps |Phi| / h.
/// An independent check of DiscreteStepJacobian, and the discrete Jacobian of loop schemes
/// that have no stability function here.
/// @throws std::invalid_argument on a wrong size of z, dt <= 0 or relative_step <= 0; what the
///   integrator throws.
Matrix LoopStepJacobianByFiniteDifference(const ClosedLoopSystem& system, Integrator& integrator,
                                          double t, double dt, const VectorConstRef& z,
                                          double relative_step = 1e-4);

/// The same Jacobian for a tracking case: one step of its loop integrator (spec.simulation.loop,
/// fixed step with a step_size dt) on the closed loop of its predictor, controller and reference
/// (the predictor of spec.model and the dynamics of spec.plant under model mismatch). In
/// sampled-data mode (spec.simulation.sample_period = h) one sample instead, as Simulate runs it:
/// the controller's rate u' at (t, x, u), the plant over [t, t + h] by the loop integrator (a
/// whole number of its steps) with u held, then u + h u'.
/// For an LTI plant with a fixed-step lookahead, a constant alpha and a constant reference the
/// step map is affine, so any step gives the exact Jacobian up to rounding (relative_step = 1 at
/// z = 0 perturbs each coordinate by 1).
/// @param z the point (x, u), size n + k.
/// @throws std::invalid_argument when the case has no plant or reference, its loop integrator
///   is not fixed-step with a step_size, z has the wrong size; as above.
/// @param spec the case: plant, reference, controller and loop integrator.
/// @param t the time the step starts at.
/// @param relative_step the difference step relative to max(1, |z_j|), > 0.
Matrix LoopStepJacobianByFiniteDifference(const ClosedLoopCase& spec, double t,
                                          const VectorConstRef& z, double relative_step = 1e-4);

}  // namespace lookahead
