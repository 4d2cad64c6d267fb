#pragma once
/// @file
/// The double constants the tests' tolerances are written in.

#include <limits>
#include <numbers>

namespace lookahead::test {

/// Machine epsilon of double, 2^-52: tolerances are multiples of it.
inline constexpr double kEps = std::numeric_limits<double>::epsilon();
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace lookahead::test
