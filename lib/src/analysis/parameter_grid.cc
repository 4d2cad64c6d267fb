#include "lookahead/analysis/parameter_grid.h"

#include <cmath>
#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

void RequireGrid(const char* context, double min, double max, int count) {
  RequireFinite(context, "min", min);
  RequireFinite(context, "max", max);
  if (!(min < max)) {
    ThrowInvalidArgument(context, "max", FormatNumber(max), "> min = " + FormatNumber(min));
  }
  if (count < 2) ThrowInvalidArgument(context, "count", std::to_string(count), ">= 2");
}

}  // namespace

std::vector<double> LinearGrid(double min, double max, int count) {
  RequireGrid("LinearGrid", min, max, count);
  std::vector<double> grid(count);
  for (int i = 0; i < count; ++i) {
    grid[i] = min + (max - min) * static_cast<double>(i) / static_cast<double>(count - 1);
  }
  grid.back() = max;
  return grid;
}

std::vector<double> LogGrid(double min, double max, int count) {
  RequireGrid("LogGrid", min, max, count);
  RequirePositive("LogGrid", "min", min);
  const double log_min = std::log(min);
  const double log_max = std::log(max);
  std::vector<double> grid(count);
  for (int i = 0; i < count; ++i) {
    grid[i] = std::exp(log_min + (log_max - log_min) * static_cast<double>(i) /
                                     static_cast<double>(count - 1));
  }
  grid.front() = min;
  grid.back() = max;
  return grid;
}

}  // namespace lookahead
