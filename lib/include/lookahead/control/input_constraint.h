#pragma once
/// @file
/// A smooth constraint c(x, u) >= 0 on the plant's input (and state), with its gradients in
/// closed form, as the integral control barrier function filter uses it.

#include <string>

#include "lookahead/core/types.h"

namespace lookahead {

/// c(x, u) >= 0 is the safe set; the barrier filter keeps
/// dc/du u' + dc/dx f(x, u) >= -gamma c(x, u) (Ames, Notomista, Wardi, Egerstedt 2020).
class InputConstraint {
 public:
  virtual ~InputConstraint() = default;
  /// c(x, u).
  virtual double Value(const VectorConstRef& x, const VectorConstRef& u) const = 0;
  /// dc/dx (size n) and dc/du (size k) at (x, u), exact.
  virtual void Gradients(const VectorConstRef& x, const VectorConstRef& u, VectorRef dc_dx,
                         VectorRef dc_du) const = 0;
  /// One line for summaries, e.g. "norm(u[1], u[2]) <= 3".
  virtual std::string Describe() const = 0;
};

}  // namespace lookahead
