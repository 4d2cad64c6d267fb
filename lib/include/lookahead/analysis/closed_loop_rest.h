#pragma once
/// @file
/// The rest point of a tracking case's closed loop, z* = (x*, u*) with F(z*) = 0 for
/// z' = F(z) = (f(x, u), alpha (dg/du)^{-1} (r - g(x, u))), and the Jacobian DF(z*) there,
/// for any case, including model mismatch (ClosedLoopCase::model): f is the simulated plant's,
/// g the model's prediction. Without mismatch z* is the plant's equilibrium for r
/// (equilibrium.h); with it the controller stops where the model's prediction meets r while
/// the plant rests elsewhere, so h(x*) - r is the steady-state error the mismatch causes, and
/// the spectral radius of R(dt DF(z*)) (spectral.h) decides the stability of the simulated
/// loop at that point.

#include "lookahead/core/types.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// Settings of the Newton solve in FindClosedLoopRest.
struct ClosedLoopRestOptions {
  Vector initial_z;  ///< the start (n + k); empty: the model's equilibrium for r(0)
  /// Converged when |F(z)|_inf <= tolerance * max(1, |z|_inf); > 0.
  double tolerance = 1e-11;
  int max_iterations = 50;  ///< >= 1
};

/// The rest point and the Jacobian there.
struct ClosedLoopRest {
  Vector z;         ///< (x*, u*), n + k
  Matrix jacobian;  ///< DF(z*), (n + k) x (n + k), by central differences
  Vector output;    ///< h(x*) of the simulated plant
  double residual = 0.0;  ///< |F(z*)|_inf
  /// Newton iterations spent.
  int iterations = 0;
};

/// Solves F(z) = 0 by Newton's method with central-difference Jacobians
/// (CentralDifferenceJacobian: relative accuracy about eps^(2/3)), halving the step while
/// |F|_inf does not decrease. F is evaluated at t = 0: the case's reference must be constant.
/// @throws std::invalid_argument on a bad case (ValidateClosedLoopCase), a start of the wrong
///   size or bad options; SolverError (scheme "newton-closed-loop-rest", flag NO_CONVERGENCE
///   or SINGULAR_JACOBIAN) when Newton does not converge; what the lookahead throws.
ClosedLoopRest FindClosedLoopRest(const ClosedLoopCase& spec,
                                  const ClosedLoopRestOptions& options = {});

}  // namespace lookahead
