#include "lookahead/control/ramp_reference.h"

#include <utility>

#include "lookahead/core/validation.h"

namespace lookahead {

RampReference::RampReference(Vector offset, Vector slope)
    : offset_(std::move(offset)), slope_(std::move(slope)) {
  constexpr const char* kContext = "RampReference";
  if (offset_.size() < 1) ThrowInvalidArgument(kContext, "offset size", "0", ">= 1");
  RequireDimension(kContext, "slope", slope_.size(), offset_.size());
  RequireFinite(kContext, "offset", offset_);
  RequireFinite(kContext, "slope", slope_);
}

void RampReference::Value(double t, VectorRef r) const { r = offset_ + t * slope_; }

void RampReference::Derivative(double /*t*/, VectorRef r_dot) const { r_dot = slope_; }

std::string RampReference::Describe() const {
  return "ramp(offset = " + FormatVector(offset_) + ", slope = " + FormatVector(slope_) + ")";
}

}  // namespace lookahead
