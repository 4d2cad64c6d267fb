#include "lookahead/systems/ode_system.h"

#include "lookahead/systems/finite_difference_jacobian.h"

namespace lookahead {

void OdeSystem::DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                                  MatrixRef dfdx, MatrixRef dfdu) const {
  const Eigen::Index n = state_dimension();
  CentralDifferenceJacobian(
      [&](const VectorConstRef& xp, VectorRef out) { Dynamics(t, xp, u, out); }, x, n, dfdx);
  if (input_dimension() > 0) {
    CentralDifferenceJacobian(
        [&](const VectorConstRef& up, VectorRef out) { Dynamics(t, x, up, out); }, u, n, dfdu);
  }
}

void OdeSystem::DynamicsAndJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                                     VectorRef xdot, MatrixRef dfdx, MatrixRef dfdu) const {
  Dynamics(t, x, u, xdot);
  DynamicsJacobians(t, x, u, dfdx, dfdu);
}

}  // namespace lookahead
