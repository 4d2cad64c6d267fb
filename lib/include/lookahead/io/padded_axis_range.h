#pragma once
/// @file
/// An axis range that keeps every point of a chart inside the frame (gnuplot's autoscale puts
/// the extreme points on the border, where a marker is cut in half).

#include <optional>
#include <vector>

#include "lookahead/io/gnuplot_figure.h"

namespace lookahead {

/// [min, max] of the values widened by `margin` times their span on each side; on a log axis
/// (log_axis) the span and the widening are of log10, and values <= 0 are skipped. A single
/// value (or all equal) gets a span of one decade on a log axis, |value| (1 when 0) on a linear
/// one. Non-finite values are skipped; none left: nullopt (autoscale).
/// @throws std::invalid_argument unless margin is finite and >= 0.
std::optional<AxisRange> PaddedAxisRange(const std::vector<double>& values, bool log_axis,
                                         double margin = 0.1);

}  // namespace lookahead
