#include "lookahead/analysis/leading_order_fit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <boost/math/tools/minima.hpp>

#include "lookahead/analysis/line_fit.h"
#include "lookahead/core/validation.h"

namespace lookahead {

namespace {

constexpr double kLowestScaledCoefficient = -0.99;  // d h_max: keeps 1 + d h >= 0.01
constexpr double kHighestScaledCoefficient = 4.0;
constexpr int kScanPoints = 500;

// The straight-line part for a given d: log|e| - log(1 + d h) against log h.
struct Profile {
  const std::vector<double>& log_h;
  const std::vector<double>& h;
  const std::vector<double>& log_e;

  std::optional<LineFit> Line(double d, double* sum_of_squares) const {
    std::vector<double> y(log_e.size());
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = log_e[i] - std::log1p(d * h[i]);
    std::optional<LineFit> line = FitLine(log_h, y);
    if (line && sum_of_squares) {
      double sum = 0.0;
      for (std::size_t i = 0; i < y.size(); ++i) {
        const double r = y[i] - line->intercept - line->slope * log_h[i];
        sum += r * r;
      }
      *sum_of_squares = sum;
    }
    return line;
  }

  double SumOfSquares(double d) const {
    double sum = 0.0;
    Line(d, &sum);
    return sum;
  }
};

}  // namespace

std::optional<LeadingOrderFit> FitLeadingOrderWithNextTerm(const std::vector<double>& h,
                                                           const std::vector<double>& error) {
  if (h.size() != error.size()) {
    ThrowInvalidArgument("FitLeadingOrderWithNextTerm", "error size",
                         std::to_string(error.size()),
                         "equal to the h size " + std::to_string(h.size()));
  }
  std::vector<double> steps, log_h, log_e;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!(h[i] > 0.0) || !std::isfinite(error[i]) || !(std::abs(error[i]) > 0.0)) continue;
    steps.push_back(h[i]);
    log_h.push_back(std::log(h[i]));
    log_e.push_back(std::log(std::abs(error[i])));
  }
  if (steps.size() < 4) return std::nullopt;
  const double h_max = *std::max_element(steps.begin(), steps.end());
  if (!(*std::min_element(steps.begin(), steps.end()) < h_max)) return std::nullopt;
  const Profile profile{log_h, steps, log_e};
  const double low = kLowestScaledCoefficient / h_max;
  const double high = kHighestScaledCoefficient / h_max;
  // Scan for the basin of the smallest sum of squares, then Brent's method inside it.
  const double spacing = (high - low) / kScanPoints;
  int best = 0;
  double best_sum = profile.SumOfSquares(low);
  for (int k = 1; k <= kScanPoints; ++k) {
    const double sum = profile.SumOfSquares(low + k * spacing);
    if (sum < best_sum) best_sum = sum, best = k;
  }
  if (best == 0 || best == kScanPoints) return std::nullopt;
  const auto [d, sum] = boost::math::tools::brent_find_minima(
      [&profile](double c) { return profile.SumOfSquares(c); }, low + (best - 1) * spacing,
      low + (best + 1) * spacing, 52);
  const std::optional<LineFit> line = profile.Line(d, nullptr);
  if (!line) return std::nullopt;
  LeadingOrderFit fit;
  fit.order = line->slope;
  fit.log_coefficient = line->intercept;
  fit.next_term_coefficient = d;
  fit.residual = std::sqrt(sum / static_cast<double>(steps.size()));
  fit.points = static_cast<int>(steps.size());
  return fit;
}

}  // namespace lookahead
