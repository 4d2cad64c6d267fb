// TrackingRmse: the root-mean-square of r - y over a window against a closed form, the first
// components only, an empty window and a components count beyond p.
#include "lookahead/simulation/tracking_rmse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace lookahead {
namespace {

// Samples t = 0, 0.1, ..., 1 with r - y = (t, 2 t, 100) (the third component large, so that
// including it would show).
SimulationResult RmseTestRun() {
  SimulationResult result;
  for (int i = 0; i <= 10; ++i) result.time.push_back(0.1 * i);
  result.outputs = Matrix::Zero(11, 3);
  result.references = Matrix::Zero(11, 3);
  for (int i = 0; i <= 10; ++i) {
    const double t = result.time[static_cast<std::size_t>(i)];
    result.outputs.row(i) << 1.0, -t, 5.0;
    result.references.row(i) << 1.0 + t, t, 105.0;
  }
  return result;
}

TEST(TrackingRmseTest, MeanOfSquaredErrorsOverTheWindow) {
  // Samples t = 0.5..1.0 (6 of them): sum of t^2 + 4 t^2 = 5 sum t^2, sum t^2 = 3.55.
  const double expected = std::sqrt(5.0 * 3.55 / 6.0);
  // 1e-14: a sum of 12 squares and one square root, each rounded once.
  EXPECT_NEAR(TrackingRmse(RmseTestRun(), {0.45, 1.0}, 2), expected, 1e-14);
  EXPECT_NEAR(TrackingRmse(RmseTestRun(), {0.45, 1.0}, 1), std::sqrt(3.55 / 6.0), 1e-14);
  // All components (default): the constant 100 dominates.
  EXPECT_NEAR(TrackingRmse(RmseTestRun(), {0.45, 1.0}), std::sqrt((5.0 * 3.55 + 6.0e4) / 6.0), 1e-12);
}

TEST(TrackingRmseTest, EmptyWindowIsNanAndTooManyComponentsRefused) {
  EXPECT_TRUE(std::isnan(TrackingRmse(RmseTestRun(), {2.0, 3.0}, 1)));
  try {
    TrackingRmse(RmseTestRun(), {0.0, 1.0}, 4);
    FAIL() << "components = 4 of p = 3 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("components = 4"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace lookahead
