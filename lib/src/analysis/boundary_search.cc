#include "lookahead/analysis/boundary_search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <boost/math/tools/toms748_solve.hpp>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr const char* kBoundarySearchContext = "FindCrossings";

void ValidateSearch(const std::vector<double>& grid, const BoundarySearchOptions& options) {
  if (grid.size() < 2) {
    ThrowInvalidArgument(kBoundarySearchContext, "grid size", std::to_string(grid.size()), ">= 2");
  }
  for (std::size_t i = 0; i < grid.size(); ++i) {
    RequireFinite(kBoundarySearchContext, "grid point", grid[i]);
    if (i > 0 && !(grid[i] > grid[i - 1])) {
      ThrowInvalidArgument(kBoundarySearchContext, "grid[" + std::to_string(i) + "]",
                           FormatNumber(grid[i]),
                           "> grid[" + std::to_string(i - 1) + "] = " + FormatNumber(grid[i - 1]) +
                               " (strictly increasing)");
    }
  }
  RequireNonNegative(kBoundarySearchContext, "absolute_tolerance", options.absolute_tolerance);
  RequireNonNegative(kBoundarySearchContext, "relative_tolerance", options.relative_tolerance);
  if (options.absolute_tolerance == 0.0 && options.relative_tolerance == 0.0) {
    ThrowInvalidArgument(kBoundarySearchContext, "absolute_tolerance", "0",
                         "> 0 when relative_tolerance = 0");
  }
  if (options.max_iterations < 1) {
    ThrowInvalidArgument(kBoundarySearchContext, "max_iterations",
                         std::to_string(options.max_iterations), ">= 1");
  }
}

// Refines a bracket [a, b] with s(a) s(b) < 0 by TOMS 748.
Crossing Refine(const std::function<double(double)>& s, double a, double b, double fa, double fb,
                const BoundarySearchOptions& options) {
  int evaluations = 0;
  auto counted = [&](double p) {
    ++evaluations;
    return s(p);
  };
  auto converged = [&](double lower, double upper) {
    return std::abs(upper - lower) <=
           options.absolute_tolerance + options.relative_tolerance * std::abs(lower);
  };
  std::uintmax_t iterations = static_cast<std::uintmax_t>(options.max_iterations);
  const std::pair<double, double> bracket =
      boost::math::tools::toms748_solve(counted, a, b, fa, fb, converged, iterations);
  Crossing crossing;
  crossing.lower = std::min(bracket.first, bracket.second);
  crossing.upper = std::max(bracket.first, bracket.second);
  crossing.location = 0.5 * (crossing.lower + crossing.upper);
  crossing.direction = fa < 0.0 ? +1 : -1;
  crossing.residual = std::abs(s(crossing.location));
  crossing.evaluations = evaluations + 1;
  return crossing;
}

}  // namespace

std::vector<Crossing> FindCrossingsFromSamples(const std::function<double(double)>& s,
                                               const std::vector<double>& grid,
                                               const std::vector<double>& values,
                                               const BoundarySearchOptions& options) {
  ValidateSearch(grid, options);
  if (values.size() != grid.size()) {
    ThrowInvalidArgument(kBoundarySearchContext, "values size", std::to_string(values.size()),
                         "equal to the grid size " + std::to_string(grid.size()));
  }
  std::vector<Crossing> crossings;
  // The last finite, nonzero sample: a sign change against it is a root in between (zeros on
  // the grid are roots themselves, reported where the sign differs across them).
  std::ptrdiff_t last = -1;
  std::ptrdiff_t pending_zero = -1;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double value = values[i];
    if (!std::isfinite(value)) {
      last = -1;
      pending_zero = -1;
      continue;
    }
    if (value == 0.0) {
      if (pending_zero < 0) pending_zero = static_cast<std::ptrdiff_t>(i);
      continue;
    }
    if (last >= 0 && (values[last] < 0.0) != (value < 0.0)) {
      if (pending_zero >= 0) {
        Crossing crossing;
        crossing.location = crossing.lower = crossing.upper = grid[pending_zero];
        crossing.direction = values[last] < 0.0 ? +1 : -1;
        crossings.push_back(crossing);
      } else {
        const Crossing crossing = Refine(s, grid[last], grid[i], values[last], value, options);
        const double ends = std::max(std::abs(values[last]), std::abs(value));
        // A residual above both cell ends is a pole, not a root (or s is not finite there).
        const bool pole = !(crossing.residual <= ends);
        if (!(options.reject_poles && pole)) crossings.push_back(crossing);
      }
    }
    last = static_cast<std::ptrdiff_t>(i);
    pending_zero = -1;
  }
  return crossings;
}

std::vector<Crossing> FindCrossings(const std::function<double(double)>& s,
                                    const std::vector<double>& grid,
                                    const BoundarySearchOptions& options) {
  ValidateSearch(grid, options);
  std::vector<double> values(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) values[i] = s(grid[i]);
  return FindCrossingsFromSamples(s, grid, values, options);
}

std::vector<double> CrossingLocations(const std::vector<Crossing>& crossings) {
  std::vector<double> locations;
  locations.reserve(crossings.size());
  for (const Crossing& crossing : crossings) locations.push_back(crossing.location);
  std::sort(locations.begin(), locations.end());
  return locations;
}

}  // namespace lookahead
