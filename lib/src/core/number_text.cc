#include "lookahead/core/number_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

bool IsDigit(char ch) { return ch >= '0' && ch <= '9'; }

std::string Shown(const std::string& text) {
  constexpr std::size_t kShownLength = 40;
  if (text.size() <= kShownLength) return "\"" + text + "\"";
  return "\"" + text.substr(0, kShownLength) + "...\" (" + std::to_string(text.size()) +
         " characters)";
}

// Digits from position i on; returns the position after them.
std::size_t SkipDigits(const std::string& text, std::size_t i) {
  while (i < text.size() && IsDigit(text[i])) ++i;
  return i;
}

// The decimal grammar: [sign] digits [. digits] [(e|E) [sign] digits], the parts allowed by
// kind; at least one digit in the mantissa.
bool IsDecimal(const std::string& text, NumberKind kind) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) {
    if (kind == NumberKind::kUnsigned) return false;
    ++i;
  }
  const std::size_t integer_end = SkipDigits(text, i);
  std::size_t digits = integer_end - i;
  i = integer_end;
  if (kind == NumberKind::kReal && i < text.size() && text[i] == '.') {
    const std::size_t fraction_end = SkipDigits(text, i + 1);
    digits += fraction_end - i - 1;
    i = fraction_end;
  }
  if (digits == 0) return false;
  if (kind == NumberKind::kReal && i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
    const std::size_t exponent_end = SkipDigits(text, i);
    if (exponent_end == i) return false;
    i = exponent_end;
  }
  return i == text.size();
}

const char* KindName(NumberKind kind) {
  switch (kind) {
    case NumberKind::kReal: return "a finite decimal number";
    case NumberKind::kInteger: return "a decimal integer";
    case NumberKind::kUnsigned: return "a decimal integer >= 0 without a sign";
  }
  return "a number";
}

}  // namespace

std::string CheckNumberText(const std::string& text, NumberKind kind) {
  if (text.empty()) return std::string("empty value; must be ") + KindName(kind);
  if (!IsDecimal(text, kind)) {
    return Shown(text) + " is not " + KindName(kind) +
           " (no spaces, hexadecimal, nan or inf)";
  }
  errno = 0;
  char* end = nullptr;
  if (kind == NumberKind::kReal) {
    const double value = std::strtod(text.c_str(), &end);
    if (errno == ERANGE || !std::isfinite(value)) {
      return Shown(text) + " is out of the range of a double (magnitude between " +
             FormatNumber(std::numeric_limits<double>::min()) + " and " +
             FormatNumber(std::numeric_limits<double>::max()) + ", or 0)";
    }
  } else if (kind == NumberKind::kInteger) {
    std::strtoll(text.c_str(), &end, 10);
  } else {
    std::strtoull(text.c_str(), &end, 10);
  }
  if (errno == ERANGE) {
    return Shown(text) + " is out of the range of a " +
           (kind == NumberKind::kInteger ? "64-bit integer" : "64-bit unsigned integer");
  }
  return "";
}

}  // namespace lookahead
