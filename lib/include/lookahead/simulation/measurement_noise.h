#pragma once
/// @file
/// Seeded measurement noise on the state the controller samples (robustness experiments): a
/// counter-based Gaussian sequence, so the noise of sample j, component i depends on the seed,
/// j and i only. A run is then reproducible bit for bit whatever runs on other threads or
/// ranks, and a sweep over seeds needs no generator state.

#include <cstdint>

#include "lookahead/core/types.h"

namespace lookahead {

/// Additive white Gaussian noise on the measured state x (off by default).
struct MeasurementNoise {
  double standard_deviation = 0.0;  ///< >= 0, finite; 0 switches the noise off
  std::uint64_t seed = 0;           ///< selects the sequence

  /// True when standard_deviation > 0.
  bool enabled() const { return standard_deviation > 0.0; }
};

/// @throws std::invalid_argument naming `<context>: measurement_noise.standard_deviation` when it
///   is negative or not finite, and `measurement_noise.seed` when it is set (not 0) without
///   noise (it would select nothing).
void ValidateMeasurementNoise(const char* context, const MeasurementNoise& noise);

/// A standard normal number for (seed, sample, component): the Box-Muller transform of two
/// uniforms in (0, 1) taken from SplitMix64 hashes of the three integers (53-bit mantissas).
double StandardNormalSample(std::uint64_t seed, std::uint64_t sample, std::uint64_t component);

/// measured_i = x_i + standard_deviation * StandardNormalSample(seed, sample, i). No allocation.
/// @pre measured.size() == x.size().
void AddMeasurementNoise(const MeasurementNoise& noise, std::uint64_t sample,
                         const VectorConstRef& x, VectorRef measured);

}  // namespace lookahead
