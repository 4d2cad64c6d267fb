#include "lookahead/control/input_norm_constraint.h"

#include <algorithm>
#include <utility>

#include "lookahead/core/validation.h"

namespace lookahead {

InputNormConstraint::InputNormConstraint(std::vector<int> components, double limit)
    : components_(std::move(components)), limit_(limit) {
  constexpr const char* kContext = "InputNormConstraint";
  if (components_.empty()) ThrowInvalidArgument(kContext, "components size", "0", ">= 1");
  std::vector<int> sorted = components_;
  std::sort(sorted.begin(), sorted.end());
  if (sorted.front() < 0) {
    ThrowInvalidArgument(kContext, "components", std::to_string(sorted.front()), ">= 0");
  }
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    ThrowInvalidArgument(kContext, "components",
                         std::to_string(*std::adjacent_find(sorted.begin(), sorted.end())),
                         "distinct indices");
  }
  RequirePositive(kContext, "limit", limit_);
}

double InputNormConstraint::Value(const VectorConstRef& /*x*/, const VectorConstRef& u) const {
  double sum = 0.0;
  for (int i : components_) sum += u(i) * u(i);
  return limit_ * limit_ - sum;
}

void InputNormConstraint::Gradients(const VectorConstRef& /*x*/, const VectorConstRef& u,
                                    VectorRef dc_dx, VectorRef dc_du) const {
  dc_dx.setZero();
  dc_du.setZero();
  for (int i : components_) dc_du(i) = -2.0 * u(i);
}

std::string InputNormConstraint::Describe() const {
  std::string text = "norm(";
  for (std::size_t i = 0; i < components_.size(); ++i) {
    if (i > 0) text += ", ";
    text += "u[" + std::to_string(components_[i]) + "]";
  }
  return text + ") <= " + FormatNumber(limit_);
}

}  // namespace lookahead
