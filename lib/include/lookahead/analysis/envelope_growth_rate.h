#pragma once
/// @file
/// The growth rate of an oscillation's envelope from a simulated time series: what one sees by
/// eye in a plot (growing, undamped or decaying oscillations), measured.

#include <optional>
#include <vector>

#include "lookahead/simulation/simulation_result.h"

namespace lookahead {

/// The fitted envelope of |e(t)|.
struct EnvelopeGrowth {
  /// sigma of |e| ~ c exp(sigma t): the least-squares slope of ln(peak) against peak time, 1/s.
  double rate = 0.0;
  int peaks = 0;  ///< local maxima of |e| used in the fit
  /// Time of the first peak used, s.
  double first_peak_time = 0.0;
  /// Time of the last peak used, s.
  double last_peak_time = 0.0;
  /// The last peak over the first (exp(rate (last - first)) for a clean exponential).
  double amplitude_ratio = 0.0;
};

/// Fits the envelope of |e| over the samples with time >= t_start: the strict local maxima of
/// |e| (interior samples with |e_{i-1}| < |e_i| >= |e_{i+1}|, |e_i| > 0), ln of each against its
/// time, least squares (FitLine, line_fit.h). A non-finite sample ends the series there (a
/// diverged run).
/// @throws std::invalid_argument when time and e differ in size, time is not increasing, or
///   fewer than 2 peaks remain (not an oscillation: use a longer run or a smaller t_start).
EnvelopeGrowth FitEnvelopeGrowth(const std::vector<double>& time, const std::vector<double>& e,
                                 double t_start = 0.0);

/// As FitEnvelopeGrowth, but empty instead of throwing when fewer than min_peaks (>= 2) peaks
/// remain: for signals that may not oscillate (a decay without overshoot).
/// @throws std::invalid_argument when time and e differ in size, time is not increasing, or
///   min_peaks < 2.
std::optional<EnvelopeGrowth> TryFitEnvelopeGrowth(const std::vector<double>& time,
                                                   const std::vector<double>& e,
                                                   double t_start = 0.0, int min_peaks = 2);

/// The growth rate per unit time of the deviation e = y_output - target_output of a recorded
/// run over t >= t_start: the envelope rate (FitEnvelopeGrowth) when |e| has at least 2 peaks
/// there, otherwise the least-squares slope of ln|e| against t over the finite, nonzero samples
/// (a deviation that does not oscillate is its own envelope). Positive: growing.
/// @throws std::invalid_argument when output is out of range or fewer than 2 samples qualify.
double DeviationGrowthRate(const SimulationResult& result, double target_output,
                           double t_start, int output = 0);

}  // namespace lookahead
