#include "lookahead/simulation/measurement_noise.h"

#include <cmath>
#include <numbers>
#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
std::uint64_t MixBits(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A uniform number in (0, 1) from the top 53 bits (never 0, so the logarithm is finite).
double OpenUnitInterval(std::uint64_t bits) {
  return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;
}

}  // namespace

void ValidateMeasurementNoise(const char* context, const MeasurementNoise& noise) {
  if (!(std::isfinite(noise.standard_deviation) && noise.standard_deviation >= 0.0)) {
    ThrowInvalidArgument(context, "measurement_noise.standard_deviation",
                         FormatNumber(noise.standard_deviation), ">= 0 and finite");
  }
  // Without noise there is no sequence for a seed to select: it would change nothing.
  if (!noise.enabled() && noise.seed != 0) {
    ThrowInvalidArgument(context, "measurement_noise.seed", std::to_string(noise.seed),
                         "0 unless measurement_noise.standard_deviation > 0 (no noise, no "
                         "sequence to select)");
  }
}

double StandardNormalSample(std::uint64_t seed, std::uint64_t sample, std::uint64_t component) {
  const std::uint64_t key = MixBits(MixBits(MixBits(seed) ^ sample) ^ component);
  const double u1 = OpenUnitInterval(MixBits(key));
  const double u2 = OpenUnitInterval(MixBits(key ^ 0xd1b54a32d192ed03ULL));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void AddMeasurementNoise(const MeasurementNoise& noise, std::uint64_t sample,
                         const VectorConstRef& x, VectorRef measured) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    measured(i) = x(i) + noise.standard_deviation *
                             StandardNormalSample(noise.seed, sample,
                                                  static_cast<std::uint64_t>(i));
  }
}

}  // namespace lookahead
