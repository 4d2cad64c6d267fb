#include "lookahead/simulation/input_limits_text.h"

#include <cstdlib>
#include <stdexcept>

#include "lookahead/core/number_text.h"

namespace lookahead {
namespace {

// One number of an --input-limits entry, by the one parser's rules.
double InputLimitNumber(const std::string& text, const std::string& entry) {
  const std::string problem = CheckNumberText(text, NumberKind::kReal);
  if (!problem.empty()) {
    throw std::invalid_argument("input_limits entry \"" + entry +
                                "\": must be U or LO:HI with decimal numbers (" + problem + ")");
  }
  return std::strtod(text.c_str(), nullptr);
}

}  // namespace

std::vector<InputInterval> ParseInputLimitsText(const std::string& text) {
  std::vector<InputInterval> intervals;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string entry = text.substr(start, comma == std::string::npos ? std::string::npos
                                                                           : comma - start);
    const std::size_t colon = entry.find(':');
    InputInterval interval{};
    if (colon == std::string::npos) {
      const double bound = InputLimitNumber(entry, entry);
      interval = {-bound, bound};
    } else {
      interval = {InputLimitNumber(entry.substr(0, colon), entry),
                  InputLimitNumber(entry.substr(colon + 1), entry)};
    }
    if (!(interval.lower < interval.upper)) {
      throw std::invalid_argument("input_limits entry \"" + entry +
                                  "\": must be U > 0 or LO:HI with LO < HI");
    }
    intervals.push_back(interval);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return intervals;
}


}  // namespace lookahead
