#pragma once
/// @file
/// The input limits a controller keeps by an integral control barrier function: a box on u and
/// general smooth constraints, with the barrier's gain gamma.

#include <memory>
#include <string>
#include <vector>

#include "lookahead/control/input_constraint.h"
#include "lookahead/core/types.h"

namespace lookahead {

/// lower_i <= u_i <= upper_i (entries may be -inf / +inf: no bound on that side) and
/// c_j(x, u) >= 0 for every constraint; none of them: no limits (the law is untouched).
struct InputLimits {
  Vector lower;  ///< empty (no box) or size k
  Vector upper;  ///< empty (no box) or size k, upper_i > lower_i
  std::vector<std::shared_ptr<const InputConstraint>> constraints;  ///< non-null
  /// gamma > 0 in 1/s: the rate may approach a bound no faster than gamma times the distance
  /// to it; forward Euler with gamma dt <= 1 then never leaves the box.
  double gamma = 20.0;

  /// True when lower and upper bounds are given (size k).
  bool has_box() const { return lower.size() > 0; }
  /// True when there is a box or a constraint: the barrier filter then runs.
  bool active() const { return has_box() || !constraints.empty(); }
};

/// A symmetric box |u_i| <= bound_i.
InputLimits SymmetricBox(const Vector& bound, double gamma = 20.0);

/// @throws std::invalid_argument naming the field: lower / upper of a size other than k or of
///   different sizes, NaN, lower_i >= upper_i, a null constraint, gamma not finite and > 0.
void ValidateInputLimits(const InputLimits& limits, int input_dimension);

/// "box [l1, u1] x [l2, u2], norm(u[1], u[2]) <= 3, gamma = 20", or "none".
std::string DescribeInputLimits(const InputLimits& limits);

/// The largest excess of recorded inputs over the box, max_{samples, i} max(0, u_i - upper_i,
/// lower_i - u_i), and over the constraints, max(0, -c_j(x, u)), on samples x n states and
/// samples x k inputs (0 when the limits are inactive; NaN rows skipped).
double MaxLimitViolation(const InputLimits& limits, const Matrix& states, const Matrix& inputs);

}  // namespace lookahead
