#pragma once
/// @file
/// The sinusoidal reference r(t) = offset + amplitude sin(omega t + phase).

#include "lookahead/control/reference.h"

namespace lookahead {

/// r(t) = offset + amplitude sin(omega t + phase), r'(t) = amplitude omega cos(omega t + phase)
/// (one frequency and phase for all components).
class SinusoidReference final : public Reference {
 public:
  /// @throws std::invalid_argument when offset is empty, the sizes differ or a value is not
  ///   finite.
  SinusoidReference(Vector offset, Vector amplitude, double omega, double phase = 0.0);

  int dimension() const override { return static_cast<int>(offset_.size()); }
  void Value(double t, VectorRef r) const override;
  void Derivative(double t, VectorRef r_dot) const override;
  std::string Describe() const override;

 private:
  Vector offset_;
  Vector amplitude_;
  double omega_;
  double phase_;
};

}  // namespace lookahead
