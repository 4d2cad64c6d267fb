#pragma once
/// @file
/// The Jacobian of the continuous closed-loop right-hand side F(z) = (f(x, u),
/// alpha (dg/du)^{-1} (r - g(x, u))) at an equilibrium, where r - g = 0 so the derivative of
/// (dg/du)^{-1} drops out:
///   J = [[df/dx, df/du], [-alpha K, -alpha I]],  K = (dg/du)^{-1} dg/dx.
/// dg/du and dg/dx come from a Predictor, so J belongs to the controller that the simulation
/// runs: the discrete lookahead (its integrator and step) and its derivative method included.
/// For an LtiPlant with the analytic derivative method J is Phi_T (paper Eq. 20, speed-up alpha).

#include "lookahead/analysis/equilibrium.h"
#include "lookahead/core/types.h"
#include "lookahead/prediction/predictor.h"

namespace lookahead {

/// The alpha-independent parts of J at an equilibrium.
struct ClosedLoopLinearization {
  Matrix dfdx;           ///< n x n
  Matrix dfdu;           ///< n x k
  Matrix feedback_gain;  ///< K = (dg/du)^{-1} dg/dx, k x n
};

/// Linearises the closed loop of `predictor` at `equilibrium` (prediction at time t).
/// @throws std::invalid_argument when the equilibrium's sizes do not match the plant;
///   SingularJacobianError when dg/du is singular (reciprocal condition below 1e-14);
///   what Predictor::Predict throws.
ClosedLoopLinearization LinearizeClosedLoop(Predictor& predictor, const Equilibrium& equilibrium,
                                            double t = 0.0);

/// Writes J = [[df/dx, df/du], [-alpha K, -alpha I]] into jacobian ((n + k) x (n + k)) without
/// allocating. @throws std::invalid_argument on alpha <= 0 or a wrong shape.
void AssembleClosedLoopJacobian(const ClosedLoopLinearization& linearization, double alpha,
                                MatrixRef jacobian);

/// LinearizeClosedLoop then AssembleClosedLoopJacobian.
Matrix ClosedLoopJacobian(Predictor& predictor, const Equilibrium& equilibrium, double alpha,
                          double t = 0.0);

}  // namespace lookahead
