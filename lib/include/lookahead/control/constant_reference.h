#pragma once
/// @file
/// The constant reference r(t) = c.

#include "lookahead/control/reference.h"

namespace lookahead {

/// r(t) = value, r'(t) = 0.
class ConstantReference final : public Reference {
 public:
  /// @throws std::invalid_argument when value is empty or not finite.
  explicit ConstantReference(Vector value);

  int dimension() const override { return static_cast<int>(value_.size()); }
  void Value(double t, VectorRef r) const override;
  void Derivative(double t, VectorRef r_dot) const override;
  std::string Describe() const override;
  /// The constant value r (for code generation).
  const Vector& value() const { return value_; }

 private:
  Vector value_;
};

}  // namespace lookahead
