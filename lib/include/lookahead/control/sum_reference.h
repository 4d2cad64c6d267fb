#pragma once
/// @file
/// The sum of references r(t) = r_1(t) + ... + r_m(t).

#include <memory>
#include <vector>

#include "lookahead/control/reference.h"

namespace lookahead {

/// r = sum of the terms, r' = sum of their derivatives. Holds one scratch vector, so Value and
/// Derivative are not thread-safe.
class SumReference final : public Reference {
 public:
  /// @param terms shared, non-null, at least one, all of one dimension.
  /// @throws std::invalid_argument on an empty list, a null term or differing dimensions.
  explicit SumReference(std::vector<std::shared_ptr<const Reference>> terms);

  int dimension() const override { return terms_.front()->dimension(); }
  void Value(double t, VectorRef r) const override;
  void Derivative(double t, VectorRef r_dot) const override;
  std::string Describe() const override;
  /// The terms, summed in this order (for code generation).
  const std::vector<std::shared_ptr<const Reference>>& terms() const { return terms_; }

 private:
  std::vector<std::shared_ptr<const Reference>> terms_;
  mutable Vector scratch_;
};

}  // namespace lookahead
