#pragma once
/// @file
/// The common period of a periodic reference: a SinusoidReference, or a SumReference of
/// sinusoids and constants, whose angular frequencies omega_i (of the components with a
/// non-zero amplitude) are all integer multiples of one fundamental omega_0. Then
/// P = 2 pi / omega_0 is the least period. The ratios omega_i / omega_1 are matched to
/// fractions a / b with b <= kMaxPeriodDenominator to 1e-9 relative (continued fractions), so
/// frequencies 1 and 1.5 give omega_0 = 0.5, P = 4 pi; 1 and sqrt(2) have no common period.

#include <optional>

#include "lookahead/control/reference.h"

namespace lookahead {

/// The largest denominator of a frequency ratio FindReferencePeriod accepts.
inline constexpr long long kMaxPeriodDenominator = 1000;

/// The least common period P > 0 of reference (see the file's description), or nothing when
/// it has none: a constant (no component varies), a ramp, an expression reference, or
/// frequencies with no common period.
/// @param reference the reference r(t); sinusoids and sums of sinusoids and constants only.
std::optional<double> FindReferencePeriod(const Reference& reference);

}  // namespace lookahead
