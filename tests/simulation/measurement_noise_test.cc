// Measurement noise: a counter-based standard normal sequence (reproducible, independent of
// call order) and its use on the sampled state.

#include "lookahead/simulation/measurement_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace lookahead {
namespace {

TEST(MeasurementNoiseTest, SamplesDependOnSeedSampleAndComponentOnly) {
  const double a = StandardNormalSample(7, 100, 1);
  EXPECT_EQ(a, StandardNormalSample(7, 100, 1));  // same counter, same number
  EXPECT_NE(a, StandardNormalSample(8, 100, 1));
  EXPECT_NE(a, StandardNormalSample(7, 101, 1));
  EXPECT_NE(a, StandardNormalSample(7, 100, 0));
  EXPECT_TRUE(std::isfinite(a));
}

// The first four moments of 200000 samples against N(0, 1). Standard errors: mean 1/sqrt(N) =
// 0.0022, variance sqrt(2/N) = 0.0032, skewness sqrt(6/N) = 0.0055, kurtosis sqrt(24/N) =
// 0.011; the tolerances are about 5 standard errors (a seeded, deterministic check).
TEST(MeasurementNoiseTest, SamplesAreStandardNormal) {
  constexpr int kSamples = 200000;
  double m1 = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (int j = 0; j < kSamples; ++j) {
    const double z = StandardNormalSample(3, static_cast<std::uint64_t>(j), 0);
    m1 += z;
    m2 += z * z;
    m3 += z * z * z;
    m4 += z * z * z * z;
  }
  m1 /= kSamples;
  m2 /= kSamples;
  m3 /= kSamples;
  m4 /= kSamples;
  EXPECT_NEAR(m1, 0.0, 0.011);
  EXPECT_NEAR(m2, 1.0, 0.016);
  EXPECT_NEAR(m3, 0.0, 0.03);
  EXPECT_NEAR(m4, 3.0, 0.06);
}

TEST(MeasurementNoiseTest, AddsScaledSamplesPerComponent) {
  MeasurementNoise noise{0.5, 11};
  Vector x(2), measured(2);
  x << 1.0, -2.0;
  AddMeasurementNoise(noise, 4, x, measured);
  EXPECT_EQ(measured(0), 1.0 + 0.5 * StandardNormalSample(11, 4, 0));
  EXPECT_EQ(measured(1), -2.0 + 0.5 * StandardNormalSample(11, 4, 1));
  EXPECT_FALSE(MeasurementNoise{}.enabled());
}

TEST(MeasurementNoiseTest, BadStandardDeviationIsRefusedByName) {
  for (double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      ValidateMeasurementNoise("SimulationConfig", MeasurementNoise{bad, 0});
      FAIL() << bad;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("measurement_noise.standard_deviation"),
                std::string::npos);
    }
  }
}

}  // namespace
}  // namespace lookahead
