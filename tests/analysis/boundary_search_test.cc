#include "lookahead/analysis/boundary_search.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "lookahead/analysis/parameter_grid.h"

namespace lookahead {
namespace {

TEST(BoundarySearchTest, ReportsEveryCrossingWithItsDirection) {
  // (p - 0.3)(p - 1.7)(p - 2.2): three roots, stable (negative) below 0.3 and in (1.7, 2.2).
  auto s = [](double p) { return (p - 0.3) * (p - 1.7) * (p - 2.2); };
  BoundarySearchOptions options;
  options.absolute_tolerance = 1e-13;
  const std::vector<Crossing> crossings = FindCrossings(s, LinearGrid(0.0, 3.0, 29), options);
  ASSERT_EQ(crossings.size(), 3u);
  const double roots[] = {0.3, 1.7, 2.2};
  const int directions[] = {+1, -1, +1};
  for (int i = 0; i < 3; ++i) {
    // The final bracket is at most the tolerance wide and contains the root.
    EXPECT_LE(crossings[i].upper - crossings[i].lower, 1e-13);
    EXPECT_NEAR(crossings[i].location, roots[i], 1e-13);
    EXPECT_EQ(crossings[i].direction, directions[i]);
    EXPECT_GT(crossings[i].evaluations, 0);
  }
}

TEST(BoundarySearchTest, ZeroOnAGridPointAndNonFiniteValues) {
  // Root exactly on the grid point 1.0; the sign changes across a NaN region (1.7, 2.3) (no
  // bracket spans it), then a root at 3.1.
  auto s = [](double p) {
    if (p > 1.7 && p < 2.3) return std::numeric_limits<double>::quiet_NaN();
    return p < 2.0 ? p - 1.0 : p - 3.1;
  };
  const std::vector<double> grid = LinearGrid(0.0, 4.0, 21);
  const std::vector<Crossing> crossings = FindCrossings(s, grid);
  ASSERT_EQ(crossings.size(), 2u);
  EXPECT_EQ(crossings[0].location, 1.0);
  EXPECT_EQ(crossings[0].lower, crossings[0].upper);
  EXPECT_EQ(crossings[0].direction, +1);
  EXPECT_NEAR(crossings[1].location, 3.1, 1e-12);
  EXPECT_EQ(crossings[1].direction, +1);
}

TEST(BoundarySearchTest, FromSamplesUsesTheGivenValues) {
  int calls = 0;
  auto s = [&](double p) {
    ++calls;
    return p * p - 2.0;
  };
  const std::vector<double> grid = LinearGrid(0.0, 2.0, 5);
  std::vector<double> values;
  for (double p : grid) values.push_back(p * p - 2.0);
  const auto crossings = FindCrossingsFromSamples(s, grid, values);
  ASSERT_EQ(crossings.size(), 1u);
  EXPECT_NEAR(crossings[0].location, std::sqrt(2.0), 1e-12);
  EXPECT_EQ(calls, crossings[0].evaluations);
}

TEST(BoundarySearchTest, PolesAreNotCrossings) {
  // 1 / (p - 1) changes sign through a pole at 1; (p - 2.5) / (p - 1) has a root at 2.5 too.
  auto s = [](double p) { return (p - 2.5) / (p - 1.0); };
  const std::vector<double> grid = LinearGrid(0.05, 4.0, 40);
  const auto crossings = FindCrossings(s, grid);
  ASSERT_EQ(crossings.size(), 1u);
  EXPECT_NEAR(crossings[0].location, 2.5, 1e-12);
  BoundarySearchOptions keep;
  keep.reject_poles = false;
  EXPECT_EQ(FindCrossings(s, grid, keep).size(), 2u);
}

TEST(BoundarySearchTest, RejectsBadInput) {
  auto s = [](double p) { return p; };
  EXPECT_THROW(FindCrossings(s, {1.0}), std::invalid_argument);
  EXPECT_THROW(FindCrossings(s, {1.0, 0.5, 2.0}), std::invalid_argument);
  BoundarySearchOptions options;
  options.absolute_tolerance = 0.0;
  EXPECT_THROW(FindCrossings(s, {-1.0, 1.0}, options), std::invalid_argument);
  EXPECT_THROW(FindCrossingsFromSamples(s, {-1.0, 1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(LinearGrid(2.0, 1.0, 10), std::invalid_argument);  // range reversed
  EXPECT_THROW(LinearGrid(0.0, 1.0, 1), std::invalid_argument);   // < 2 points
  EXPECT_THROW(LogGrid(0.0, 1.0, 10), std::invalid_argument);     // log of 0
}

TEST(ParameterGridTest, EndsAreExact) {
  const std::vector<double> grid = LogGrid(0.01, 20.0, 7);
  EXPECT_EQ(grid.front(), 0.01);
  EXPECT_EQ(grid.back(), 20.0);
  // Geometric spacing: constant ratio to rounding.
  EXPECT_NEAR(grid[2] / grid[1], grid[5] / grid[4], 1e-14);
}

}  // namespace
}  // namespace lookahead
