#pragma once
/// @file
/// A plant of the method: x' = f(x, u), y = h(x) (paper Eqs. 11-12).

#include <string>

#include "lookahead/systems/ode_system.h"

namespace lookahead {

/// x' = f(x, u), y = h(x), x in R^n, u in R^k, y in R^p (p = k for the method: the controller
/// inverts the square Jacobian dg/du). Built-in plants are autonomous and ignore t in Dynamics.
class Plant : public OdeSystem {
 public:
  /// A short name for summaries, e.g. "inverted-pendulum".
  virtual std::string name() const = 0;

  /// p, the output dimension. Defaults to the input dimension k.
  virtual int output_dimension() const { return input_dimension(); }

  /// Writes h(x) into y (size p).
  virtual void Output(const VectorConstRef& x, VectorRef y) const = 0;

  /// True when OutputJacobian is exact (overridden).
  virtual bool has_analytic_output_jacobian() const { return false; }

  /// Writes dh/dx (p x n). Default: central finite differences, same step rule as
  /// OdeSystem::DynamicsJacobians.
  virtual void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const;

  /// True when the plant gives its second derivatives (DynamicsSecondDerivatives and
  /// OutputSecondDerivatives): exact for ExpressionPlant (differentiated by GiNaC when made),
  /// written out for InvertedPendulumPlant and LtiPlant. False by default; the
  /// second-order sensitivities (prediction/second_order_sensitivities.h) refuse such a plant.
  virtual bool has_second_derivatives() const { return false; }

  /// Writes the second derivatives of f in z = (x, u), m = n + k, into d2f (m x (n m)):
  /// columns i m .. i m + m - 1 are the symmetric Hessian of f_i,
  /// d2f(a, i m + b) = d^2 f_i / (dz_a dz_b), z_a = x_a for a < n and u_(a - n) beyond.
  /// Caller-owned storage, no allocation; safe from several threads (as Dynamics).
  /// The default throws std::invalid_argument naming the plant (has_second_derivatives() is
  /// false).
  virtual void DynamicsSecondDerivatives(double t, const VectorConstRef& x,
                                         const VectorConstRef& u, MatrixRef d2f) const;

  /// Writes the second derivatives of h in x into d2h (n x (p n)): columns i n .. i n + n - 1
  /// are the symmetric Hessian of h_i, d2h(a, i n + b) = d^2 h_i / (dx_a dx_b). Caller-owned
  /// storage, no allocation. The default throws std::invalid_argument naming the plant.
  virtual void OutputSecondDerivatives(const VectorConstRef& x, MatrixRef d2h) const;
};

}  // namespace lookahead
