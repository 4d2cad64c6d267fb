#include "lookahead/integrators/fixed_step_grid.h"

#include <cmath>
#include <limits>

#include "lookahead/core/validation.h"

namespace lookahead {

void ValidateFixedStepSettings(const FixedStepSettings& settings) {
  constexpr const char* kContext = "FixedStepSettings";
  if (settings.step_size && settings.step_count) {
    ThrowInvalidArgument(kContext, "step_size", FormatNumber(*settings.step_size),
                         "unset when step_count = " + std::to_string(*settings.step_count) +
                             " is set (give one of the two)");
  }
  if (settings.step_size) RequirePositive(kContext, "step_size", *settings.step_size);
  if (settings.step_count && *settings.step_count < 1) {
    ThrowInvalidArgument(kContext, "step_count", std::to_string(*settings.step_count), ">= 1");
  }
}

FixedStepGrid::FixedStepGrid(double t0, double t1, const FixedStepSettings& settings)
    : t0_(t0), t1_(t1) {
  constexpr int kDefaultStepCount = 100;
  if (settings.step_size) {
    const double quotient = (t1 - t0) / *settings.step_size;
    const double nearest = std::round(quotient);
    // A quotient within 64 eps of an integer is that integer: rounding in (t1 - t0) / h must not
    // add a sliver step.
    const double slack = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, quotient);
    const double count = std::abs(quotient - nearest) <= slack ? nearest : std::ceil(quotient);
    count_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(count));
    h_ = *settings.step_size;
  } else {
    count_ = settings.step_count ? *settings.step_count : kDefaultStepCount;
    h_ = (t1 - t0) / static_cast<double>(count_);
  }
}

}  // namespace lookahead
