#pragma once
/// @file
/// The equilibrium (x*, u*) of a plant for a constant target r: f(x*, u*) = 0, h(x*) = r. At
/// such a point the lookahead returns g = h(x*) = r whatever the lookahead integrator (the
/// model stays at rest), so (x*, u*) is also an equilibrium of every simulated closed loop.

#include "lookahead/core/types.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// A plant state and input at rest.
struct Equilibrium {
  Vector x;  ///< n
  Vector u;  ///< k
};

/// Settings of the Newton solve in FindEquilibrium.
struct EquilibriumOptions {
  Vector initial_x;  ///< empty: zero
  Vector initial_u;  ///< empty: zero
  /// Converged when |[f; h - r]|_inf <= tolerance * max(1, |r|_inf); > 0.
  double tolerance = 1e-13;
  int max_iterations = 50;  ///< >= 1
};

/// Solves F(x, u) = [f(x, u); h(x) - r] = 0 by Newton's method with the Jacobian
/// [[df/dx, df/du], [dh/dx, 0]] ((n + k) x (n + k), square since p = k), halving the step
/// while |F| does not decrease. Affine plants (LtiPlant) converge in one step.
/// @param target r, size p = k.
/// @throws std::invalid_argument when p != k, the target or a start has the wrong size or is not
///   finite, or an option is out of range; SolverError (flag NO_CONVERGENCE or
///   SINGULAR_JACOBIAN) when Newton does not converge.
/// @param plant the plant, with p = k outputs and inputs.
/// @param options the start and the convergence settings.
Equilibrium FindEquilibrium(const Plant& plant, const VectorConstRef& target,
                            const EquilibriumOptions& options = {});

}  // namespace lookahead
