#include "test_utilities/duffing_plant.h"

namespace lookahead::test {

void DuffingPlant::Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                            VectorRef xdot) const {
  xdot(0) = x(1);
  xdot(1) = -x(0) - beta_ * x(0) * x(0) * x(0) - delta_ * x(1) + u(0);
}

void DuffingPlant::DynamicsJacobians(double /*t*/, const VectorConstRef& x,
                                     const VectorConstRef& /*u*/, MatrixRef dfdx,
                                     MatrixRef dfdu) const {
  dfdx << 0.0, 1.0, -1.0 - 3.0 * beta_ * x(0) * x(0), -delta_;
  dfdu << 0.0, 1.0;
}

void DuffingPlant::Output(const VectorConstRef& x, VectorRef y) const {
  y(0) = x(0) + gamma_ * x(0) * x(1);
}

void DuffingPlant::OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const {
  dhdx << 1.0 + gamma_ * x(1), gamma_ * x(0);
}

}  // namespace lookahead::test
