#include "lookahead/analysis/line_fit.h"

#include <cmath>
#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {

namespace {

void RequireSameSize(const char* context, const std::vector<double>& x,
                     const std::vector<double>& y) {
  if (x.size() != y.size()) {
    ThrowInvalidArgument(context, "y size", std::to_string(y.size()),
                         "equal to the x size " + std::to_string(x.size()));
  }
}

}  // namespace

std::optional<LineFit> FitLine(const std::vector<double>& x, const std::vector<double>& y) {
  RequireSameSize("FitLine", x, y);
  if (x.size() < 2) return std::nullopt;
  const double count = static_cast<double>(x.size());
  double mean_x = 0.0, mean_y = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mean_x += x[i] / count;
    mean_y += y[i] / count;
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mean_x) * (y[i] - mean_y);
    sxx += (x[i] - mean_x) * (x[i] - mean_x);
  }
  if (!(sxx > 0.0)) return std::nullopt;
  LineFit fit;
  fit.slope = sxy / sxx;
  fit.intercept = mean_y - fit.slope * mean_x;
  fit.points = static_cast<int>(x.size());
  return fit;
}

std::optional<LineFit> FitLogLogLine(const std::vector<double>& x, const std::vector<double>& y,
                                     double floor) {
  RequireSameSize("FitLogLogLine", x, y);
  std::vector<double> log_x, log_y;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0) || !std::isfinite(y[i]) || !(std::abs(y[i]) > floor)) continue;
    log_x.push_back(std::log(x[i]));
    log_y.push_back(std::log(std::abs(y[i])));
  }
  return FitLine(log_x, log_y);
}

}  // namespace lookahead
