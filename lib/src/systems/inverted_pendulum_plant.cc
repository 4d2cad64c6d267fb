#include "lookahead/systems/inverted_pendulum_plant.h"

#include "lookahead/core/validation.h"

namespace lookahead {

InvertedPendulumPlant::InvertedPendulumPlant(double a, double b) : a_(a), b_(b) {
  RequireFinite("InvertedPendulumPlant", "a", a);
  RequireFinite("InvertedPendulumPlant", "b", b);
}

void InvertedPendulumPlant::Output(const VectorConstRef& x, VectorRef y) const {
  EvaluateOutput(x, y);
}

void InvertedPendulumPlant::OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const {
  EvaluateOutputJacobian(x, dhdx);
}

}  // namespace lookahead
