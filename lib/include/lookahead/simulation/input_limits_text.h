#pragma once
/// @file
/// The input box written as text (the --input-limits flag, the Python keyword input_limits):
/// "U" (|u_i| <= U), "LO:HI", or one such entry per input, comma-separated.

#include <string>
#include <vector>

namespace lookahead {

/// One input's interval.
struct InputInterval {
  double lower;  ///< LO
  double upper;  ///< HI > LO
};

/// Parses comma-separated entries, each "U" (the interval [-U, U], U > 0) or "LO:HI"
/// (LO < HI), numbers by CheckNumberText's rules. One entry applies to every input, otherwise
/// there is one per input (checked against the plant by the case's validation).
/// @throws std::invalid_argument "input_limits entry \"x\": must be U > 0 or LO:HI with LO < HI
///   (...)" naming the bad entry.
std::vector<InputInterval> ParseInputLimitsText(const std::string& text);

}  // namespace lookahead
