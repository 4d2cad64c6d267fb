#include "lookahead/control/sinusoid_reference.h"

#include <cmath>
#include <utility>

#include "lookahead/core/validation.h"

namespace lookahead {

SinusoidReference::SinusoidReference(Vector offset, Vector amplitude, double omega, double phase)
    : offset_(std::move(offset)), amplitude_(std::move(amplitude)), omega_(omega), phase_(phase) {
  constexpr const char* kContext = "SinusoidReference";
  if (offset_.size() < 1) ThrowInvalidArgument(kContext, "offset size", "0", ">= 1");
  RequireDimension(kContext, "amplitude", amplitude_.size(), offset_.size());
  RequireFinite(kContext, "offset", offset_);
  RequireFinite(kContext, "amplitude", amplitude_);
  RequireFinite(kContext, "omega", omega_);
  RequireFinite(kContext, "phase", phase_);
}

void SinusoidReference::Value(double t, VectorRef r) const {
  r = offset_ + std::sin(omega_ * t + phase_) * amplitude_;
}

void SinusoidReference::Derivative(double t, VectorRef r_dot) const {
  r_dot = (omega_ * std::cos(omega_ * t + phase_)) * amplitude_;
}

std::string SinusoidReference::Describe() const {
  return "sinusoid(offset = " + FormatVector(offset_) + ", amplitude = " +
         FormatVector(amplitude_) + ", omega = " + FormatNumber(omega_) +
         ", phase = " + FormatNumber(phase_) + ")";
}

}  // namespace lookahead
