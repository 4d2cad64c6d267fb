#include "lookahead/analysis/envelope_growth_rate.h"

#include <cmath>
#include <string>

#include "lookahead/analysis/line_fit.h"
#include "lookahead/core/validation.h"

namespace lookahead {

namespace {

constexpr const char* kEnvelopeGrowthContext = "FitEnvelopeGrowth";

// The fit over the peaks after t_start; rate and the peak times are set only with >= 2 peaks.
EnvelopeGrowth FitPeaks(const std::vector<double>& time, const std::vector<double>& e,
                        double t_start) {
  if (time.size() != e.size()) {
    ThrowInvalidArgument(kEnvelopeGrowthContext, "e size", std::to_string(e.size()),
                         "equal to the time size " + std::to_string(time.size()));
  }
  RequireFinite(kEnvelopeGrowthContext, "t_start", t_start);
  std::size_t end = e.size();
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!std::isfinite(e[i]) || !std::isfinite(time[i])) {
      end = i;
      break;
    }
    if (i > 0 && !(time[i] > time[i - 1])) {
      ThrowInvalidArgument(kEnvelopeGrowthContext, "time[" + std::to_string(i) + "]",
                           FormatNumber(time[i]), "> the previous sample time (increasing)");
    }
  }
  // ln|e_peak| = c + rate t over the strict local maxima after t_start.
  std::vector<double> peak_time, peak_log;
  EnvelopeGrowth growth;
  double first_value = 0.0, last_value = 0.0;
  for (std::size_t i = 1; i + 1 < end; ++i) {
    if (time[i] < t_start) continue;
    const double previous = std::abs(e[i - 1]);
    const double value = std::abs(e[i]);
    const double next = std::abs(e[i + 1]);
    if (!(previous < value && value >= next) || value == 0.0) continue;
    if (peak_time.empty()) first_value = value;
    last_value = value;
    peak_time.push_back(time[i]);
    peak_log.push_back(std::log(value));
  }
  growth.peaks = static_cast<int>(peak_time.size());
  if (growth.peaks < 2) return growth;
  // Peak times strictly increase, so the fit exists.
  growth.rate = FitLine(peak_time, peak_log)->slope;
  growth.first_peak_time = peak_time.front();
  growth.last_peak_time = peak_time.back();
  growth.amplitude_ratio = last_value / first_value;
  return growth;
}

}  // namespace

std::optional<EnvelopeGrowth> TryFitEnvelopeGrowth(const std::vector<double>& time,
                                                   const std::vector<double>& e, double t_start,
                                                   int min_peaks) {
  if (min_peaks < 2)
    ThrowInvalidArgument(kEnvelopeGrowthContext, "min_peaks", std::to_string(min_peaks), ">= 2");
  const EnvelopeGrowth growth = FitPeaks(time, e, t_start);
  if (growth.peaks < min_peaks) return std::nullopt;
  return growth;
}

EnvelopeGrowth FitEnvelopeGrowth(const std::vector<double>& time, const std::vector<double>& e,
                                 double t_start) {
  const EnvelopeGrowth growth = FitPeaks(time, e, t_start);
  if (growth.peaks < 2) {
    ThrowInvalidArgument(kEnvelopeGrowthContext, "peaks after t_start",
                         std::to_string(growth.peaks),
                         ">= 2 (an oscillation over the fitted window)");
  }
  return growth;
}

double DeviationGrowthRate(const SimulationResult& result, double target_output, double t_start,
                           int output) {
  constexpr const char* kEnvelopeGrowthContext = "DeviationGrowthRate";
  if (output < 0 || output >= result.outputs.cols()) {
    ThrowInvalidArgument(kEnvelopeGrowthContext, "output", std::to_string(output),
                         "in [0, " + std::to_string(result.outputs.cols()) + ")");
  }
  std::vector<double> e(result.sample_count());
  for (std::size_t i = 0; i < e.size(); ++i) {
    e[i] = result.outputs(static_cast<Eigen::Index>(i), output) - target_output;
  }
  if (const auto growth = TryFitEnvelopeGrowth(result.time, e, t_start)) return growth->rate;
  std::vector<double> t, log_e;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (result.time[i] < t_start || !std::isfinite(e[i]) || e[i] == 0.0) continue;
    t.push_back(result.time[i]);
    log_e.push_back(std::log(std::abs(e[i])));
  }
  const std::optional<LineFit> fit = FitLine(t, log_e);
  if (!fit) {
    ThrowInvalidArgument(kEnvelopeGrowthContext, "samples after t_start", std::to_string(t.size()),
                         ">= 2 finite, nonzero deviations");
  }
  return fit->slope;
}

}  // namespace lookahead
