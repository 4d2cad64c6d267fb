#pragma once
/// @file
/// Analytic fixtures shared by the tests: systems with closed-form flows and sensitivities.

#include <string>

#include <gtest/gtest.h>

#include "lookahead/core/types.h"
#include "lookahead/systems/ode_system.h"

namespace lookahead::test {

/// x' = lambda x + u (n = k = 1): x(t) = e^{lambda t} x0 + (e^{lambda t} - 1) u / lambda.
class ScalarLinearSystem : public OdeSystem {
 public:
  explicit ScalarLinearSystem(double lambda) : lambda_(lambda) {}
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 1; }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override;
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override;
  /// Exact x(t0 + duration), dx/dx0, dx/du.
  double Flow(double duration, double x0, double u) const;
  double FlowDx0(double duration) const;
  double FlowDu(double duration) const;

 private:
  double lambda_;
};

/// Harmonic oscillator with forcing: x1' = x2, x2' = -omega^2 x1 + u.
class HarmonicOscillator : public OdeSystem {
 public:
  explicit HarmonicOscillator(double omega) : omega_(omega) {}
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override;
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override;
  /// Exact state after duration from x0 with u held.
  Vector Flow(double duration, const Vector& x0, double u) const;

 private:
  double omega_;
};

/// x' = t^p (no state coupling, k = 0): x(t1) = x(t0) + (t1^{p+1} - t0^{p+1}) / (p + 1). A scheme
/// of order q integrates it exactly for p <= q - 1.
class PolynomialInTime : public OdeSystem {
 public:
  explicit PolynomialInTime(int power) : power_(power) {}
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 0; }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override;
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override;

 private:
  int power_;
};

/// max |a - b| / max(1, max |b|): a relative error that stays meaningful near zero.
double RelativeError(const MatrixConstRef& a, const MatrixConstRef& b);

}  // namespace lookahead::test
