#include "lookahead/systems/inverted_pendulum_plant.h"

#include "lookahead/core/validation.h"

namespace lookahead {

InvertedPendulumPlant::InvertedPendulumPlant(double a, double b) : a_(a), b_(b) {
  RequireFinite("InvertedPendulumPlant", "a", a);
  RequireFinite("InvertedPendulumPlant", "b", b);
}

void InvertedPendulumPlant::Output(const VectorConstRef& x, VectorRef y) const { y[0] = x[0]; }

void InvertedPendulumPlant::OutputJacobian(const VectorConstRef& /*x*/, MatrixRef dhdx) const {
  dhdx(0, 0) = 1.0;
  dhdx(0, 1) = 0.0;
}

}  // namespace lookahead
