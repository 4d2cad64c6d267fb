#include "lookahead/analysis/envelope_growth_rate.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace lookahead {
namespace {

TEST(EnvelopeGrowthRateTest, RecoversTheRateOfADampedAndAGrowingOscillation) {
  for (const double sigma : {-0.3, 0.05, 0.2}) {
    std::vector<double> t, e;
    for (int i = 0; i <= 30000; ++i) {
      t.push_back(1e-3 * i);
      e.push_back(std::exp(sigma * t.back()) * std::cos(2.2 * t.back() + 0.4));
    }
    const EnvelopeGrowth growth = FitEnvelopeGrowth(t, e, 2.0);
    // Peaks sampled every 1e-3 s: each log-peak is off by at most (omega dt)^2 / 2 ~ 2.4e-6,
    // which over a 28 s baseline bounds the slope error by ~ 1e-6 per unit time.
    EXPECT_NEAR(growth.rate, sigma, 1e-5) << sigma;
    EXPECT_GT(growth.peaks, 15);
    EXPECT_GE(growth.first_peak_time, 2.0);
    EXPECT_NEAR(std::log(growth.amplitude_ratio) /
                    (growth.last_peak_time - growth.first_peak_time),
                sigma, 1e-5);
  }
}

TEST(EnvelopeGrowthRateTest, StopsAtTheFirstNonFiniteSample) {
  std::vector<double> t, e;
  for (int i = 0; i <= 20000; ++i) {
    t.push_back(1e-3 * i);
    e.push_back(i > 15000 ? std::numeric_limits<double>::infinity()
                          : std::exp(0.1 * t.back()) * std::sin(3.0 * t.back()));
  }
  const EnvelopeGrowth growth = FitEnvelopeGrowth(t, e);
  EXPECT_LT(growth.last_peak_time, 15.0);
  EXPECT_NEAR(growth.rate, 0.1, 1e-5);  // as above
}

TEST(EnvelopeGrowthRateTest, RejectsBadInput) {
  EXPECT_THROW(FitEnvelopeGrowth({0.0, 1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(FitEnvelopeGrowth({0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}), std::invalid_argument);
  // A monotone decay has no peaks: not an oscillation.
  std::vector<double> t, e;
  for (int i = 0; i < 100; ++i) {
    t.push_back(i);
    e.push_back(std::exp(-0.1 * i));
  }
  EXPECT_THROW(FitEnvelopeGrowth(t, e), std::invalid_argument);
}

TEST(EnvelopeGrowthRateTest, TryFitIsEmptyWithTooFewPeaks) {
  std::vector<double> t, e;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(0.01 * i);
    e.push_back(std::exp(-t.back()));  // monotone: no local maximum
  }
  EXPECT_FALSE(TryFitEnvelopeGrowth(t, e).has_value());
  // |sin t| peaks three times in [0, 10] (pi/2, 3 pi/2, 5 pi/2): min_peaks decides.
  for (std::size_t i = 0; i < t.size(); ++i) e[i] = std::sin(t[i]);
  const auto three = TryFitEnvelopeGrowth(t, e, 0.0, 3);
  ASSERT_TRUE(three.has_value());
  EXPECT_EQ(three->peaks, 3);
  EXPECT_FALSE(TryFitEnvelopeGrowth(t, e, 0.0, 4).has_value());
  EXPECT_THROW(TryFitEnvelopeGrowth(t, e, 0.0, 1), std::invalid_argument);
}

SimulationResult OneOutputRun(const std::vector<double>& t, const std::vector<double>& y) {
  SimulationResult result;
  result.time = t;
  result.outputs.resize(static_cast<Eigen::Index>(t.size()), 1);
  for (std::size_t i = 0; i < t.size(); ++i) result.outputs(static_cast<Eigen::Index>(i), 0) = y[i];
  return result;
}

TEST(EnvelopeGrowthRateTest, DeviationGrowthRateOfAnOscillationAndOfAMonotoneDecay) {
  std::vector<double> t, oscillating, monotone;
  for (int i = 0; i <= 20000; ++i) {
    t.push_back(1e-3 * i);
    oscillating.push_back(2.0 + std::exp(-0.2 * t.back()) * std::cos(3.0 * t.back()));
    monotone.push_back(2.0 + std::exp(-0.4 * t.back()));
  }
  // Envelope of the oscillation about the target 2 (peaks sampled every 1e-3 s: as above).
  EXPECT_NEAR(DeviationGrowthRate(OneOutputRun(t, oscillating), 2.0, 1.0), -0.2, 1e-5);
  // No peaks: ln|e| itself is a line of slope -0.4 (the rounding of (2 + e) - 2, 4e-16 against
  // e >= e^{-8} = 3e-4, moves ln|e| by at most 1e-12).
  EXPECT_NEAR(DeviationGrowthRate(OneOutputRun(t, monotone), 2.0, 1.0), -0.4, 1e-9);
  EXPECT_THROW(DeviationGrowthRate(OneOutputRun(t, monotone), 2.0, 1.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
