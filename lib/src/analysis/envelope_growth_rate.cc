#include "lookahead/analysis/envelope_growth_rate.h"

#include <cmath>
#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {

EnvelopeGrowth FitEnvelopeGrowth(const std::vector<double>& time, const std::vector<double>& e,
                                 double t_start) {
  constexpr const char* kContext = "FitEnvelopeGrowth";
  if (time.size() != e.size()) {
    ThrowInvalidArgument(kContext, "e size", std::to_string(e.size()),
                         "equal to the time size " + std::to_string(time.size()));
  }
  RequireFinite(kContext, "t_start", t_start);
  std::size_t end = e.size();
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!std::isfinite(e[i]) || !std::isfinite(time[i])) {
      end = i;
      break;
    }
    if (i > 0 && !(time[i] > time[i - 1])) {
      ThrowInvalidArgument(kContext, "time[" + std::to_string(i) + "]", FormatNumber(time[i]),
                           "> the previous sample time (increasing)");
    }
  }
  // Least squares ln|e_peak| = c + rate t over the strict local maxima after t_start.
  double sum_t = 0.0, sum_y = 0.0, sum_tt = 0.0, sum_ty = 0.0;
  EnvelopeGrowth growth;
  double first_value = 0.0, last_value = 0.0;
  for (std::size_t i = 1; i + 1 < end; ++i) {
    if (time[i] < t_start) continue;
    const double previous = std::abs(e[i - 1]);
    const double value = std::abs(e[i]);
    const double next = std::abs(e[i + 1]);
    if (!(previous < value && value >= next) || value == 0.0) continue;
    const double log_value = std::log(value);
    sum_t += time[i];
    sum_y += log_value;
    sum_tt += time[i] * time[i];
    sum_ty += time[i] * log_value;
    if (growth.peaks == 0) {
      growth.first_peak_time = time[i];
      first_value = value;
    }
    growth.last_peak_time = time[i];
    last_value = value;
    ++growth.peaks;
  }
  if (growth.peaks < 2) {
    ThrowInvalidArgument(kContext, "peaks after t_start", std::to_string(growth.peaks),
                         ">= 2 (an oscillation over the fitted window)");
  }
  const double count = growth.peaks;
  const double mean_t = sum_t / count;
  const double denominator = sum_tt - count * mean_t * mean_t;
  growth.rate = (sum_ty - mean_t * sum_y) / denominator;
  growth.amplitude_ratio = last_value / first_value;
  return growth;
}

}  // namespace lookahead
