#pragma once
/// @file
/// A scalar function evaluated on a 2-D parameter grid on all cores, e.g. the spectral radius
/// over (T, alpha) or (T, dt).

#include <chrono>
#include <functional>
#include <vector>

#include "lookahead/core/types.h"

namespace lookahead {

/// The most points of a grid, x.size() * y.size(): 10^6 values are 8 MB, and at the 10-100 us
/// of one closed-loop stability point (ClosedLoopStabilityAnalyzer) 10 s to minutes per core.
inline constexpr long long kMaxGridPoints = 1000000;

/// f(x, y) for one worker thread.
using GridFunction = std::function<double(double x, double y)>;
/// Makes one GridFunction per worker (e.g. a lambda owning a Clone() of an analyzer); called
/// on the calling thread, once per worker, before the workers start.
using GridFunctionFactory = std::function<GridFunction()>;

/// Settings of EvaluateOnGrid.
struct StabilityMapOptions {
  /// Worker threads; 0: std::thread::hardware_concurrency() (at least 1). Never more than the
  /// number of rows.
  int threads = 0;
  /// Called on the calling thread with (rows done, rows total) at most every progress_interval
  /// and once at the end; may be empty.
  std::function<void(long long done, long long total)> progress;
  /// The least time between two progress calls.
  std::chrono::milliseconds progress_interval{200};
};

/// What EvaluateOnGrid measured.
struct StabilityMapStatistics {
  /// The worker threads used.
  int threads = 0;
  /// Wall time of the evaluation, s.
  double wall_seconds = 0.0;
  /// Points evaluated, x.size() times y.size().
  long long points = 0;
};

/// values(i, j) = f(x[i], y[j]). Workers take whole rows (one x, all y in increasing order) from
/// a shared counter, so a function that caches per x (ClosedLoopStabilityAnalyzer caches the
/// lookahead per T) computes it once per row. The first exception thrown by any worker stops
/// the others (after their current row) and is rethrown here.
/// @throws std::invalid_argument when x or y is empty, the grid has more than kMaxGridPoints
///   points, or threads < 0; what f throws.
Matrix EvaluateOnGrid(const std::vector<double>& x, const std::vector<double>& y,
                      const GridFunctionFactory& factory, const StabilityMapOptions& options = {},
                      StabilityMapStatistics* statistics = nullptr);

}  // namespace lookahead
