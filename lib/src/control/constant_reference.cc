#include "lookahead/control/constant_reference.h"

#include <utility>

#include "lookahead/core/validation.h"

namespace lookahead {

ConstantReference::ConstantReference(Vector value) : value_(std::move(value)) {
  constexpr const char* kContext = "ConstantReference";
  if (value_.size() < 1) ThrowInvalidArgument(kContext, "value size", "0", ">= 1");
  RequireFinite(kContext, "value", value_);
}

void ConstantReference::Value(double /*t*/, VectorRef r) const { r = value_; }

void ConstantReference::Derivative(double /*t*/, VectorRef r_dot) const { r_dot.setZero(); }

std::string ConstantReference::Describe() const {
  return "constant(" + FormatVector(value_) + ")";
}

}  // namespace lookahead
