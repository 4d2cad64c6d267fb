#pragma once
/// @file
/// Least-squares straight lines, the fits the analyses report: observed orders of convergence
/// (slope of log error against log step), how a boundary moves with the step (log-log slope of
/// T*(dt) - T*), and envelope growth rates (slope of log peak against time).

#include <optional>
#include <vector>

namespace lookahead {

/// y ~ intercept + slope x.
struct LineFit {
  /// The slope, in units of y per unit of x.
  double slope = 0.0;
  /// y at x = 0.
  double intercept = 0.0;
  int points = 0;  ///< the points the fit used
};

/// Least squares over all points (x_i, y_i), centred (two-pass) sums. Empty with fewer than two
/// points or when every x is the same. @throws std::invalid_argument when the sizes differ.
std::optional<LineFit> FitLine(const std::vector<double>& x, const std::vector<double>& y);

/// FitLine of (log x_i, log |y_i|) over the points with x_i > 0 and finite |y_i| > floor: the
/// exponent p of |y| ~ c x^p. @throws std::invalid_argument when the sizes differ.
std::optional<LineFit> FitLogLogLine(const std::vector<double>& x, const std::vector<double>& y,
                                     double floor = 0.0);

}  // namespace lookahead
