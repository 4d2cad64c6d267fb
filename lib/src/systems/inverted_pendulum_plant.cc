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

void InvertedPendulumPlant::DynamicsSecondDerivatives(double /*t*/, const VectorConstRef& x,
                                                      const VectorConstRef& /*u*/,
                                                      MatrixRef d2f) const {
  d2f.setZero();
  d2f(0, 3) = -a_ * std::sin(x[0]);  // d^2 (a sin x1) / dx1^2, Hessian of f_2 from column 3
}

void InvertedPendulumPlant::OutputSecondDerivatives(const VectorConstRef& /*x*/,
                                                    MatrixRef d2h) const {
  d2h.setZero();
}

}  // namespace lookahead
