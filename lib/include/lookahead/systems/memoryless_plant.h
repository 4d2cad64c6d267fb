#pragma once
/// @file
/// Memoryless plants y = g(u) (paper Sec. II.A, Eq. 3).

#include <functional>
#include <string>

#include "lookahead/core/types.h"

namespace lookahead {

/// y = g(u), g: R^k -> R^k continuously differentiable with nonsingular Jacobian.
class MemorylessPlant {
 public:
  virtual ~MemorylessPlant() = default;
  /// A short name for summaries, e.g. "cubic".
  virtual std::string name() const = 0;
  /// k, the input (and output) dimension.
  virtual int dimension() const = 0;
  /// Writes g(u) into y.
  virtual void Evaluate(const VectorConstRef& u, VectorRef y) const = 0;
  /// Writes dg/du (k x k) into jacobian.
  virtual void Jacobian(const VectorConstRef& u, MatrixRef jacobian) const = 0;
};

/// A memoryless plant from two callables (g and its Jacobian).
class FunctionMemorylessPlant : public MemorylessPlant {
 public:
  /// Writes g(u) into its second argument (size k).
  using Function = std::function<void(const VectorConstRef&, VectorRef)>;
  /// Writes dg/du (k x k) into its second argument.
  using JacobianFunction = std::function<void(const VectorConstRef&, MatrixRef)>;
  /// @throws std::invalid_argument when dimension < 1 or a callable is empty.
  FunctionMemorylessPlant(std::string name, int dimension, Function g, JacobianFunction dg_du);

  /// The name it was created with.
  std::string name() const override { return name_; }
  int dimension() const override { return dimension_; }
  void Evaluate(const VectorConstRef& u, VectorRef y) const override;
  void Jacobian(const VectorConstRef& u, MatrixRef jacobian) const override;

 private:
  std::string name_;
  int dimension_;
  Function g_;
  JacobianFunction dg_du_;
};

/// Scalar cubic y = u^3 + c u (c > 0 keeps dg/du = 3u^2 + c > 0).
/// @throws std::invalid_argument unless c is finite and > 0.
FunctionMemorylessPlant MakeCubicMemorylessPlant(double c = 1.0);
/// Scalar y = tanh(u) + c u (c > 0 keeps the derivative positive).
/// @throws std::invalid_argument unless c is finite and > 0.
FunctionMemorylessPlant MakeTanhMemorylessPlant(double c = 0.5);
/// Two-dimensional y = M u + 0.1 * (sin u1, sin u2) with M = [[2, 1], [0.5, 1.5]] (invertible
/// Jacobian everywhere since M is diagonally dominant by more than 0.1).
FunctionMemorylessPlant MakeCoupledMemorylessPlant();

}  // namespace lookahead
