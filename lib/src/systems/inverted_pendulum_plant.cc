#include "lookahead/systems/inverted_pendulum_plant.h"

#include <cmath>

#include "lookahead/core/validation.h"

namespace lookahead {

InvertedPendulumPlant::InvertedPendulumPlant(double a, double b) : a_(a), b_(b) {
  RequireFinite("InvertedPendulumPlant", "a", a);
  RequireFinite("InvertedPendulumPlant", "b", b);
}

void InvertedPendulumPlant::Dynamics(double /*t*/, const VectorConstRef& x,
                                     const VectorConstRef& u, VectorRef xdot) const {
  xdot[0] = x[1];
  xdot[1] = a_ * std::sin(x[0]) - b_ * x[1] + u[0];
}

void InvertedPendulumPlant::DynamicsJacobians(double /*t*/, const VectorConstRef& x,
                                              const VectorConstRef& /*u*/, MatrixRef dfdx,
                                              MatrixRef dfdu) const {
  dfdx(0, 0) = 0.0;
  dfdx(0, 1) = 1.0;
  dfdx(1, 0) = a_ * std::cos(x[0]);
  dfdx(1, 1) = -b_;
  dfdu(0, 0) = 0.0;
  dfdu(1, 0) = 1.0;
}

void InvertedPendulumPlant::DynamicsAndJacobians(double /*t*/, const VectorConstRef& x,
                                                 const VectorConstRef& u, VectorRef xdot,
                                                 MatrixRef dfdx, MatrixRef dfdu) const {
  // sin and cos of the one angle side by side (the compiler forms one sincos call).
  const double sine = std::sin(x[0]);
  const double cosine = std::cos(x[0]);
  xdot[0] = x[1];
  xdot[1] = a_ * sine - b_ * x[1] + u[0];
  dfdx(0, 0) = 0.0;
  dfdx(0, 1) = 1.0;
  dfdx(1, 0) = a_ * cosine;
  dfdx(1, 1) = -b_;
  dfdu(0, 0) = 0.0;
  dfdu(1, 0) = 1.0;
}

void InvertedPendulumPlant::Output(const VectorConstRef& x, VectorRef y) const { y[0] = x[0]; }

void InvertedPendulumPlant::OutputJacobian(const VectorConstRef& /*x*/, MatrixRef dhdx) const {
  dhdx(0, 0) = 1.0;
  dhdx(0, 1) = 0.0;
}

}  // namespace lookahead
