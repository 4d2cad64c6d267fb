#include "test_utilities/analytic_systems.h"

#include <cmath>

namespace lookahead::test {

void ScalarLinearSystem::Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                                  VectorRef xdot) const {
  xdot[0] = lambda_ * x[0] + u[0];
}
void ScalarLinearSystem::DynamicsJacobians(double /*t*/, const VectorConstRef& /*x*/,
                                           const VectorConstRef& /*u*/, MatrixRef dfdx,
                                           MatrixRef dfdu) const {
  dfdx(0, 0) = lambda_;
  dfdu(0, 0) = 1.0;
}
double ScalarLinearSystem::Flow(double duration, double x0, double u) const {
  return FlowDx0(duration) * x0 + FlowDu(duration) * u;
}
double ScalarLinearSystem::FlowDx0(double duration) const { return std::exp(lambda_ * duration); }
double ScalarLinearSystem::FlowDu(double duration) const {
  return std::expm1(lambda_ * duration) / lambda_;
}

void HarmonicOscillator::Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                                  VectorRef xdot) const {
  xdot[0] = x[1];
  xdot[1] = -omega_ * omega_ * x[0] + u[0];
}
void HarmonicOscillator::DynamicsJacobians(double /*t*/, const VectorConstRef& /*x*/,
                                           const VectorConstRef& /*u*/, MatrixRef dfdx,
                                           MatrixRef dfdu) const {
  dfdx << 0.0, 1.0, -omega_ * omega_, 0.0;
  dfdu << 0.0, 1.0;
}
Vector HarmonicOscillator::Flow(double duration, const Vector& x0, double u) const {
  // Shift to the equilibrium x1* = u / omega^2, then rotate.
  const double w2 = omega_ * omega_;
  const double e = x0[0] - u / w2;
  const double c = std::cos(omega_ * duration);
  const double s = std::sin(omega_ * duration);
  Vector x(2);
  x[0] = u / w2 + c * e + s * x0[1] / omega_;
  x[1] = -omega_ * s * e + c * x0[1];
  return x;
}

void PolynomialInTime::Dynamics(double t, const VectorConstRef& /*x*/,
                                const VectorConstRef& /*u*/, VectorRef xdot) const {
  xdot[0] = std::pow(t, power_);
}
void PolynomialInTime::DynamicsJacobians(double /*t*/, const VectorConstRef& /*x*/,
                                         const VectorConstRef& /*u*/, MatrixRef dfdx,
                                         MatrixRef /*dfdu*/) const {
  dfdx(0, 0) = 0.0;
}

double RelativeError(const MatrixConstRef& a, const MatrixConstRef& b) {
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

}  // namespace lookahead::test
