#pragma once
/// @file
/// The ramp reference r(t) = offset + slope t.

#include "lookahead/control/reference.h"

namespace lookahead {

/// r(t) = offset + slope t, r'(t) = slope.
class RampReference final : public Reference {
 public:
  /// @throws std::invalid_argument when offset is empty, the sizes differ or an entry is not
  ///   finite.
  RampReference(Vector offset, Vector slope);

  int dimension() const override { return static_cast<int>(offset_.size()); }
  void Value(double t, VectorRef r) const override;
  void Derivative(double t, VectorRef r_dot) const override;
  std::string Describe() const override;
  /// The offset r(0) (for code generation).
  const Vector& offset() const { return offset_; }
  /// The slope r' (for code generation).
  const Vector& slope() const { return slope_; }

 private:
  Vector offset_;
  Vector slope_;
};

}  // namespace lookahead
