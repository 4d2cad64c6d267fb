#include "lookahead/control/gain_schedule.h"

#include "lookahead/core/validation.h"

namespace lookahead {

GainSchedule::GainSchedule(double alpha) : alpha0_(alpha), alpha_(alpha) {
  RequirePositive("GainSchedule", "alpha", alpha);
}

GainSchedule GainSchedule::Ramp(double alpha0, double alpha, double ramp_time) {
  constexpr const char* kContext = "GainSchedule";
  RequirePositive(kContext, "alpha0", alpha0);
  RequirePositive(kContext, "alpha", alpha);
  RequirePositive(kContext, "ramp_time", ramp_time);
  GainSchedule schedule;
  schedule.alpha0_ = alpha0;
  schedule.alpha_ = alpha;
  schedule.ramp_time_ = ramp_time;
  return schedule;
}

double GainSchedule::Value(double t) const {
  if (ramp_time_ == 0.0 || t >= ramp_time_) return alpha_;
  if (t <= 0.0) return alpha0_;
  return alpha0_ + (alpha_ - alpha0_) * (t / ramp_time_);
}

std::string GainSchedule::Describe() const {
  if (is_constant()) return "alpha = " + FormatNumber(alpha_);
  return "alpha ramp " + FormatNumber(alpha0_) + " -> " + FormatNumber(alpha_) + " over " +
         FormatNumber(ramp_time_) + " s";
}

}  // namespace lookahead
