#pragma once
/// @file
/// Inverted pendulum of paper Sec. III.B: x1' = x2, x2' = a sin(x1) - b x2 + u, y = x1.

#include <string>

#include "lookahead/systems/plant.h"

namespace lookahead {

/// x1 is the angle from the upper equilibrium, x2 the angular velocity; a, b > 0 in the paper
/// (a = 1, b = 0.2). Analytic Jacobians: df/dx = [[0, 1], [a cos x1, -b]], df/du = [0; 1].
class InvertedPendulumPlant : public Plant {
 public:
  /// @throws std::invalid_argument when a or b is not finite.
  explicit InvertedPendulumPlant(double a = 1.0, double b = 0.2);

  std::string name() const override { return "inverted-pendulum"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }

  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override;
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override;
  void DynamicsAndJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                            VectorRef xdot, MatrixRef dfdx, MatrixRef dfdu) const override;
  void Output(const VectorConstRef& x, VectorRef y) const override;
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const override;

  double a() const { return a_; }
  double b() const { return b_; }

 private:
  double a_;
  double b_;
};

}  // namespace lookahead
