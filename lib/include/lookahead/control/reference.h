#pragma once
/// @file
/// Reference signals r(t) in R^k with their analytic derivatives r'(t) (the derivative enters
/// Proposition 1's bound sup |r'| / alpha).

#include <string>

#include "lookahead/core/types.h"

namespace lookahead {

/// A reference r: R -> R^k, continuously differentiable, with its derivative in closed form.
class Reference {
 public:
  virtual ~Reference() = default;
  /// k, the dimension of r (>= 1).
  virtual int dimension() const = 0;
  /// Writes r(t) into r (size k).
  virtual void Value(double t, VectorRef r) const = 0;
  /// Writes r'(t) into r_dot (size k).
  virtual void Derivative(double t, VectorRef r_dot) const = 0;
  /// One line for summaries, e.g. "sinusoid(offset = [0.5236], amplitude = [0.3927], ...)".
  virtual std::string Describe() const = 0;
};

/// "[a, b, c]" with round-trip numbers, for Describe().
std::string FormatVector(const VectorConstRef& v);

}  // namespace lookahead
