#include "lookahead/io/padded_axis_range.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lookahead/core/validation.h"

namespace lookahead {

std::optional<AxisRange> PaddedAxisRange(const std::vector<double>& values, bool log_axis,
                                         double margin) {
  RequireNonNegative("padded axis range", "margin", margin);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (double v : values) {
    if (!std::isfinite(v) || (log_axis && v <= 0.0)) continue;
    const double w = log_axis ? std::log10(v) : v;  // the axis coordinate
    lo = std::min(lo, w);
    hi = std::max(hi, w);
  }
  if (!(lo <= hi)) return std::nullopt;
  double span = hi - lo;
  if (span == 0.0) span = log_axis ? 1.0 : (lo != 0.0 ? std::abs(lo) : 1.0);
  // A single value sits in the middle; otherwise margin * span on each side.
  const double pad = hi > lo ? margin * span : 0.5 * span;
  lo -= pad;
  hi += pad;
  if (log_axis) return AxisRange{std::pow(10.0, lo), std::pow(10.0, hi)};
  return AxisRange{lo, hi};
}

}  // namespace lookahead
