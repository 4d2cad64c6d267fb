#pragma once
/// @file
/// A limit on the Euclidean norm of some input components: c(u) = rho^2 - sum_{i in S} u_i^2.

#include <string>
#include <vector>

#include "lookahead/control/input_constraint.h"

namespace lookahead {

/// c(x, u) = rho^2 - sum_{i in S} u_i^2 >= 0, i.e. |u_S| <= rho (e.g. the quadrotor's roll and
/// pitch rates together); dc/du_i = -2 u_i on S, 0 elsewhere; dc/dx = 0.
class InputNormConstraint final : public InputConstraint {
 public:
  /// @param components S, 0-based input indices, distinct and non-empty.
  /// @param limit rho > 0.
  /// @throws std::invalid_argument on an empty or repeated S, a negative index or rho <= 0.
  InputNormConstraint(std::vector<int> components, double limit);

  double Value(const VectorConstRef& x, const VectorConstRef& u) const override;
  void Gradients(const VectorConstRef& x, const VectorConstRef& u, VectorRef dc_dx,
                 VectorRef dc_du) const override;
  /// "norm(u[1], u[2]) <= rho" with 0-based indices.
  std::string Describe() const override;

  /// S, the 0-based input indices in the norm.
  const std::vector<int>& components() const { return components_; }
  /// rho, the bound on the norm.
  double limit() const { return limit_; }

 private:
  std::vector<int> components_;
  double limit_;
};

}  // namespace lookahead
