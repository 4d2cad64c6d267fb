#pragma once
/// @file
/// A plant the toolkit does not ship, for the NMPC tests: a forced, damped Duffing oscillator
/// with a nonlinear output, all derivatives analytic.

#include <string>

#include "lookahead/systems/plant.h"

namespace lookahead::test {

/// x1' = x2, x2' = -x1 - beta x1^3 - delta x2 + u, y = x1 + gamma x1 x2.
class DuffingPlant final : public Plant {
 public:
  DuffingPlant(double beta = 0.5, double delta = 0.2, double gamma = 0.1)
      : beta_(beta), delta_(delta), gamma_(gamma) {}
  std::string name() const override { return "duffing"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override;
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override;
  void Output(const VectorConstRef& x, VectorRef y) const override;
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const override;

 private:
  double beta_, delta_, gamma_;
};

}  // namespace lookahead::test
