#pragma once
/// @file
/// The sinusoidal reference r_i(t) = offset_i + amplitude_i sin(omega_i t + phase_i).

#include "lookahead/control/reference.h"

namespace lookahead {

/// r_i(t) = offset_i + amplitude_i sin(omega_i t + phase_i),
/// r_i'(t) = amplitude_i omega_i cos(omega_i t + phase_i): each component has its own
/// amplitude, frequency and phase, so (sin t, cos t) is one reference (phases 0 and pi/2).
class SinusoidReference final : public Reference {
 public:
  /// One frequency and phase for every component.
  /// @throws std::invalid_argument when offset is empty, the sizes differ or a value is not
  ///   finite.
  SinusoidReference(Vector offset, Vector amplitude, double omega, double phase = 0.0);
  /// A frequency and a phase per component (all four vectors of one size).
  /// @throws std::invalid_argument as above, naming the vector of the wrong size.
  SinusoidReference(Vector offset, Vector amplitude, Vector omega, Vector phase);

  int dimension() const override { return static_cast<int>(offset_.size()); }
  void Value(double t, VectorRef r) const override;
  void Derivative(double t, VectorRef r_dot) const override;
  /// "sinusoid(offset = ..., amplitude = ..., omega = w, phase = p)", with vectors for omega
  /// and phase when they differ between components.
  std::string Describe() const override;
  /// The offset, per component (for code generation).
  const Vector& offset() const { return offset_; }
  /// The amplitude, per component.
  const Vector& amplitude() const { return amplitude_; }
  /// The angular frequency omega, per component.
  const Vector& omega() const { return omega_; }
  /// The phase, per component.
  const Vector& phase() const { return phase_; }

 private:
  Vector offset_;
  Vector amplitude_;
  Vector omega_;
  Vector phase_;
};

}  // namespace lookahead
