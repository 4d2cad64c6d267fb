#pragma once
/// @file
/// Parameter grids for boundary searches and stability maps, computed (never accumulated).

#include <vector>

namespace lookahead {

/// count points min + i (max - min) / (count - 1), the last exactly max.
/// @throws std::invalid_argument unless min < max, both finite, and count >= 2.
std::vector<double> LinearGrid(double min, double max, int count);

/// count points geometrically spaced from min to max (both > 0), the ends exact.
/// @throws std::invalid_argument unless 0 < min < max, both finite, and count >= 2.
std::vector<double> LogGrid(double min, double max, int count);

}  // namespace lookahead
