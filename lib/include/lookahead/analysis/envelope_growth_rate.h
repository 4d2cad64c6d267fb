#pragma once
/// @file
/// The growth rate of an oscillation's envelope from a simulated time series: what one sees by
/// eye in a plot (growing, undamped or decaying oscillations), measured.

#include <vector>

namespace lookahead {

/// The fitted envelope of |e(t)|.
struct EnvelopeGrowth {
  /// sigma of |e| ~ c exp(sigma t): the least-squares slope of ln(peak) against peak time, 1/s.
  double rate = 0.0;
  int peaks = 0;  ///< local maxima of |e| used in the fit
  double first_peak_time = 0.0;
  double last_peak_time = 0.0;
  /// The last peak over the first (exp(rate (last - first)) for a clean exponential).
  double amplitude_ratio = 0.0;
};

/// Fits the envelope of |e| over the samples with time >= t_start: the strict local maxima of
/// |e| (interior samples with |e_{i-1}| < |e_i| >= |e_{i+1}|), ln of each against its time, least
/// squares. A non-finite sample ends the series there (a diverged run).
/// @throws std::invalid_argument when time and e differ in size, time is not increasing, or
///   fewer than 2 peaks remain (not an oscillation: use a longer run or a smaller t_start).
EnvelopeGrowth FitEnvelopeGrowth(const std::vector<double>& time, const std::vector<double>& e,
                                 double t_start = 0.0);

}  // namespace lookahead
