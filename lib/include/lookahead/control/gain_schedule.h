#pragma once
/// @file
/// The speed-up alpha(t) of the controller (paper Eq. 9, Eq. 15 times alpha): constant, or a
/// linear ramp that softens the start-up jerk.

#include <string>

namespace lookahead {

/// alpha(t) = alpha (constant), or alpha0 + (alpha - alpha0) t / ramp_time for 0 <= t <=
/// ramp_time and alpha after (alpha0 before t = 0).
class GainSchedule {
 public:
  /// The constant alpha = 1 of the paper's basic law.
  GainSchedule() = default;
  /// The constant alpha. @throws std::invalid_argument unless alpha > 0 and finite.
  explicit GainSchedule(double alpha);
  /// The ramp from alpha0 at t = 0 to alpha at t = ramp_time.
  /// @throws std::invalid_argument unless alpha0, alpha and ramp_time are > 0 and finite.
  static GainSchedule Ramp(double alpha0, double alpha, double ramp_time);

  /// alpha(t) > 0.
  double Value(double t) const;

  /// True for a constant alpha (no ramp).
  bool is_constant() const { return ramp_time_ == 0.0; }
  /// alpha: the constant, or the value the ramp ends at.
  double final_alpha() const { return alpha_; }
  /// alpha0 of a ramp (for a constant gain, the constant).
  double initial_alpha() const { return alpha0_; }
  /// The ramp's duration in s; 0 for a constant gain.
  double ramp_time() const { return ramp_time_; }
  /// "alpha = 5" or "alpha ramp 1 -> 5 over 2 s".
  std::string Describe() const;

 private:
  double alpha0_ = 1.0;
  double alpha_ = 1.0;
  double ramp_time_ = 0.0;  // 0: constant
};

}  // namespace lookahead
