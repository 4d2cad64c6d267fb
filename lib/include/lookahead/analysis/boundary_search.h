#pragma once
/// @file
/// Stability boundaries of a scalar indicator s(p) (negative: stable), e.g. rho(T) - 1 or
/// max Re lambda(T): every sign change on a grid is bracketed and refined with TOMS 748
/// (Alefeld, Potra and Shi; boost::math::tools::toms748_solve), and all crossings are reported.

#include <functional>
#include <vector>

namespace lookahead {

/// One root of the indicator.
struct Crossing {
  double location = 0.0;  ///< the root, the midpoint of the final bracket
  double lower = 0.0;     ///< final bracket [lower, upper], upper - lower <= tolerance
  /// The final bracket's upper end.
  double upper = 0.0;
  /// +1 when s goes from negative (stable) to positive (unstable) as p increases, -1 otherwise.
  int direction = 0;
  int evaluations = 0;  ///< indicator evaluations spent in the refinement
  double residual = 0.0;  ///< |s(location)|
};

/// Settings of the refinement.
struct BoundarySearchOptions {
  /// The bracket is refined until upper - lower <= absolute_tolerance + relative_tolerance
  /// |lower|; both >= 0, not both 0.
  double absolute_tolerance = 1e-12;
  /// The tolerance relative to |lower|, >= 0 (see absolute_tolerance).
  double relative_tolerance = 0.0;
  int max_iterations = 200;  ///< per crossing, >= 1
  /// A sign change through a pole (s -> +-infinity, e.g. where dg/du changes sign and K blows
  /// up) is not a boundary: when |s(location)| after refinement exceeds the larger |s| at the
  /// ends of its grid cell, the sign change is dropped (a root's residual is far below both).
  bool reject_poles = true;
};

/// Finds every sign change of s between neighbouring points of `grid` (strictly increasing, at
/// least 2 points) and refines each. A grid point where s is exactly 0 is reported as a
/// crossing of zero width (once, when the sign differs across it). Non-finite values split the
/// grid: no bracket spans them. Roots closer together than the grid spacing (an even number
/// of sign changes in one cell) are not seen: choose the grid accordingly.
/// @throws std::invalid_argument on a bad grid or options; what s throws.
std::vector<Crossing> FindCrossings(const std::function<double(double)>& s,
                                    const std::vector<double>& grid,
                                    const BoundarySearchOptions& options = {});

/// As FindCrossings with s already evaluated on the grid (values[i] = s(grid[i])), e.g. one
/// column of a stability map; s is called only to refine.
/// @throws std::invalid_argument also when values.size() != grid.size().
std::vector<Crossing> FindCrossingsFromSamples(const std::function<double(double)>& s,
                                               const std::vector<double>& grid,
                                               const std::vector<double>& values,
                                               const BoundarySearchOptions& options = {});

/// The crossings' locations, in increasing order.
std::vector<double> CrossingLocations(const std::vector<Crossing>& crossings);

}  // namespace lookahead
