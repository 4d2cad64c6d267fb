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
};

}  // namespace lookahead
