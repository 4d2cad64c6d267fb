#include "lookahead/control/sinusoid_reference.h"

#include <cmath>
#include <utility>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

bool AllEqual(const Vector& values) {
  return (values.array() == values(0)).all();
}

}  // namespace

SinusoidReference::SinusoidReference(Vector offset, Vector amplitude, double omega, double phase)
    : SinusoidReference(offset, std::move(amplitude),
                        Vector::Constant(std::max<Eigen::Index>(offset.size(), 1), omega),
                        Vector::Constant(std::max<Eigen::Index>(offset.size(), 1), phase)) {}

SinusoidReference::SinusoidReference(Vector offset, Vector amplitude, Vector omega, Vector phase)
    : offset_(std::move(offset)),
      amplitude_(std::move(amplitude)),
      omega_(std::move(omega)),
      phase_(std::move(phase)) {
  constexpr const char* kContext = "SinusoidReference";
  if (offset_.size() < 1) ThrowInvalidArgument(kContext, "offset size", "0", ">= 1");
  RequireDimension(kContext, "amplitude", amplitude_.size(), offset_.size());
  RequireDimension(kContext, "omega", omega_.size(), offset_.size());
  RequireDimension(kContext, "phase", phase_.size(), offset_.size());
  RequireFinite(kContext, "offset", offset_);
  RequireFinite(kContext, "amplitude", amplitude_);
  RequireFinite(kContext, "omega", omega_);
  RequireFinite(kContext, "phase", phase_);
}

// Component by component with std::sin / std::cos (Eigen's vectorised sin may round
// differently), so one frequency and phase give the same values as a scalar formula.
void SinusoidReference::Value(double t, VectorRef r) const {
  for (Eigen::Index i = 0; i < offset_.size(); ++i) {
    r(i) = offset_(i) + std::sin(omega_(i) * t + phase_(i)) * amplitude_(i);
  }
}

void SinusoidReference::Derivative(double t, VectorRef r_dot) const {
  for (Eigen::Index i = 0; i < offset_.size(); ++i) {
    r_dot(i) = (omega_(i) * std::cos(omega_(i) * t + phase_(i))) * amplitude_(i);
  }
}

std::string SinusoidReference::Describe() const {
  const std::string omega = AllEqual(omega_) ? FormatNumber(omega_(0)) : FormatVector(omega_);
  const std::string phase = AllEqual(phase_) ? FormatNumber(phase_(0)) : FormatVector(phase_);
  return "sinusoid(offset = " + FormatVector(offset_) + ", amplitude = " +
         FormatVector(amplitude_) + ", omega = " + omega + ", phase = " + phase + ")";
}

}  // namespace lookahead
