#include "lookahead/kernels/fixed_step_grid.h"

#include <algorithm>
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
    // A quotient within rounding of an integer is that integer: rounding must not add a sliver
    // step. t1 - t0 carries an error of about eps * max(|t0|, |t1|) (the interval [255, 256] of
    // a long run is known to ~6e-14 only), and the division adds eps * quotient.
    const double eps = std::numeric_limits<double>::epsilon();
    const double time_scale = std::max({1.0, std::abs(t0), std::abs(t1)});
    const double slack = 64.0 * eps * (std::max(1.0, quotient) + time_scale / *settings.step_size);
    const double count = std::abs(quotient - nearest) <= slack ? nearest : std::ceil(quotient);
    count_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(count));
    h_ = *settings.step_size;
  } else {
    count_ = settings.step_count ? *settings.step_count : kDefaultStepCount;
    h_ = (t1 - t0) / static_cast<double>(count_);
  }
}

}  // namespace lookahead
