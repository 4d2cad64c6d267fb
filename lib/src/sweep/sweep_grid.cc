#include "lookahead/sweep/sweep_grid.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <system_error>

namespace lookahead {
namespace {

[[noreturn]] void ThrowGridError(const std::string& field, const std::string& message) {
  throw std::invalid_argument("Invalid grid field " + field + ": " + message);
}

// A strict decimal number: all of `text`, finite (no hex, nan, inf, spaces, '+').
std::optional<double> ParseDecimal(const std::string& text) {
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || stop != end || !std::isfinite(value)) return std::nullopt;
  for (char ch : text) {  // from_chars takes "infinity" and "nan" spelt out, rejected above
    if (!(std::isdigit(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == 'e' ||
          ch == 'E')) {
      return std::nullopt;
    }
  }
  return value;
}

std::optional<long long> ParseInteger(const std::string& text) {
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end) return std::nullopt;
  return value;
}

bool IsNameCharacter(char ch) {
  return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '+' ||
         ch == '.';
}

// A field: dotted segments of [A-Za-z_][A-Za-z0-9_]*, each optionally followed by [N].
bool IsFieldPath(const std::string& field) {
  std::size_t i = 0;
  const auto identifier_start = [](char ch) {
    return std::isalpha(static_cast<unsigned char>(ch)) || ch == '_';
  };
  while (true) {
    if (i >= field.size() || !identifier_start(field[i])) return false;
    while (i < field.size() && (std::isalnum(static_cast<unsigned char>(field[i])) ||
                                field[i] == '_' || field[i] == '-')) {
      ++i;
    }
    if (i < field.size() && field[i] == '[') {
      const std::size_t close = field.find(']', i);
      if (close == std::string::npos || close == i + 1) return false;
      for (std::size_t j = i + 1; j < close; ++j) {
        if (!std::isdigit(static_cast<unsigned char>(field[j]))) return false;
      }
      i = close + 1;
    }
    if (i == field.size()) return true;
    if (field[i] != '.') return false;
    ++i;
  }
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t stop = text.find(separator, start);
    parts.push_back(text.substr(start, stop - start));
    if (stop == std::string::npos) return parts;
    start = stop + 1;
  }
}

SweepValue NumberValue(double number) { return {FormatSweepNumber(number), number}; }

double RangeNumber(const std::string& field, const std::string& text, const std::string& what) {
  const std::optional<double> value = ParseDecimal(text);
  if (!value) ThrowGridError(field, what + " \"" + text + "\" is not a decimal number");
  return *value;
}

std::size_t RangeCount(const std::string& field, const std::string& text) {
  const std::optional<long long> count = ParseInteger(text);
  if (!count || *count < 1 || static_cast<std::size_t>(*count) > kMaxSweepAxisValues) {
    ThrowGridError(field, "COUNT \"" + text + "\" must be an integer from 1 to " +
                              std::to_string(kMaxSweepAxisValues));
  }
  return static_cast<std::size_t>(*count);
}

// lin:FIRST:LAST:COUNT and log:FIRST:LAST:COUNT.
std::vector<SweepValue> SpacedValues(const std::string& field,
                                     const std::vector<std::string>& parts, bool logarithmic) {
  const std::string kind = logarithmic ? "log" : "lin";
  if (parts.size() != 4) {
    ThrowGridError(field, "\"" + parts[0] + ":...\" takes " + kind + ":FIRST:LAST:COUNT");
  }
  const double first = RangeNumber(field, parts[1], "FIRST");
  const double last = RangeNumber(field, parts[2], "LAST");
  const std::size_t count = RangeCount(field, parts[3]);
  if (logarithmic && !(first > 0.0 && last > 0.0)) {
    ThrowGridError(field, "a log range needs FIRST > 0 and LAST > 0");
  }
  if (count == 1 && first != last) {
    ThrowGridError(field, "COUNT 1 needs FIRST = LAST");
  }
  std::vector<SweepValue> values;
  for (std::size_t i = 0; i < count; ++i) {
    double value = first;
    if (i + 1 == count) {
      value = last;  // the ends exactly as written
    } else if (i > 0) {
      const double fraction = static_cast<double>(i) / static_cast<double>(count - 1);
      value = logarithmic
                  ? std::exp(std::log(first) + fraction * (std::log(last) - std::log(first)))
                  : first + fraction * (last - first);
    }
    values.push_back(NumberValue(value));
  }
  return values;
}

// seq:FIRST:LAST[:STEP].
std::vector<SweepValue> IntegerValues(const std::string& field,
                                      const std::vector<std::string>& parts) {
  if (parts.size() != 3 && parts.size() != 4) {
    ThrowGridError(field, "\"seq:...\" takes seq:FIRST:LAST or seq:FIRST:LAST:STEP");
  }
  const std::optional<long long> first = ParseInteger(parts[1]);
  const std::optional<long long> last = ParseInteger(parts[2]);
  const std::optional<long long> step = parts.size() == 4 ? ParseInteger(parts[3]) : 1LL;
  if (!first || !last) ThrowGridError(field, "seq takes integers FIRST and LAST");
  if (!step || *step < 1) ThrowGridError(field, "seq's STEP must be an integer >= 1");
  if (*last < *first) ThrowGridError(field, "seq needs FIRST <= LAST");
  // Integers beyond 2^53 would not survive the double every value is held in.
  constexpr long long kExact = 1LL << 53;
  if (*first < -kExact || *last > kExact) ThrowGridError(field, "seq's ends must be within 2^53");
  if (static_cast<unsigned long long>(*last - *first) / static_cast<unsigned long long>(*step) >=
      kMaxSweepAxisValues) {
    ThrowGridError(field, "more than " + std::to_string(kMaxSweepAxisValues) + " values");
  }
  std::vector<SweepValue> values;
  for (long long value = *first; value <= *last; value += *step) {
    values.push_back(NumberValue(static_cast<double>(value)));
  }
  return values;
}

std::vector<SweepValue> ListValues(const std::string& field, const std::string& text) {
  std::vector<SweepValue> values;
  for (const std::string& item : Split(text, ',')) {
    if (item.empty()) ThrowGridError(field, "empty value in \"" + text + "\"");
    if (const std::optional<double> number = ParseDecimal(item)) {
      values.push_back(NumberValue(*number));
      continue;
    }
    const bool numeric_start = std::isdigit(static_cast<unsigned char>(item[0])) ||
                               item[0] == '-' || item[0] == '.';
    std::string lower;
    for (char ch : item) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (lower == "nan" || lower == "inf" || lower == "infinity") {
      ThrowGridError(field, "\"" + item + "\" is not a finite number");
    }
    for (char ch : item) {
      if (!IsNameCharacter(ch) || numeric_start) {
        ThrowGridError(field, "\"" + item + "\" is neither a decimal number nor a name");
      }
    }
    values.push_back({item, std::nullopt});
  }
  if (values.size() > kMaxSweepAxisValues) {
    ThrowGridError(field, "more than " + std::to_string(kMaxSweepAxisValues) + " values");
  }
  return values;
}

}  // namespace

std::string FormatSweepNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

SweepAxis ParseSweepAxis(const std::string& spec) {
  const std::size_t equals = spec.find('=');
  if (equals == std::string::npos) {
    throw std::invalid_argument("Invalid grid \"" + spec + "\": expected FIELD=VALUES");
  }
  SweepAxis axis;
  axis.field = spec.substr(0, equals);
  axis.spec = spec.substr(equals + 1);
  if (!IsFieldPath(axis.field)) {
    throw std::invalid_argument("Invalid grid field \"" + axis.field +
                                "\": expected a dotted path such as controller.T or "
                                "simulation.x0[1]");
  }
  if (axis.spec.empty()) ThrowGridError(axis.field, "no values after '='");
  const std::vector<std::string> parts = Split(axis.spec, ':');
  if (parts.size() == 1) {
    axis.values = ListValues(axis.field, axis.spec);
  } else if (parts[0] == "lin" || parts[0] == "log") {
    axis.values = SpacedValues(axis.field, parts, parts[0] == "log");
  } else if (parts[0] == "seq") {
    axis.values = IntegerValues(axis.field, parts);
  } else {
    ThrowGridError(axis.field, "unknown range \"" + parts[0] +
                                   ":\" (a list a,b,c or lin:, log:, seq:)");
  }
  return axis;
}

const SweepValue* SweepPoint::Find(const std::string& field) const {
  for (const auto& [name, value] : values) {
    if (name == field) return &value;
  }
  return nullptr;
}

SweepGrid::SweepGrid(std::vector<SweepAxis> axes, SweepCombination combination)
    : axes_(std::move(axes)), combination_(combination) {
  if (axes_.empty()) {
    throw std::invalid_argument("Invalid grid: no axis (give --grid FIELD=VALUES)");
  }
  std::set<std::string> fields;
  for (const SweepAxis& axis : axes_) {
    if (axis.values.empty()) ThrowGridError(axis.field, "no values");
    if (!fields.insert(axis.field).second) ThrowGridError(axis.field, "given twice");
  }
  if (combination_ == SweepCombination::kZip) {
    for (const SweepAxis& axis : axes_) {
      if (axis.values.size() != axes_.front().values.size()) {
        ThrowGridError(axis.field, std::to_string(axis.values.size()) +
                                       " values; zipped with " + axes_.front().field + " (" +
                                       std::to_string(axes_.front().values.size()) +
                                       " values) it needs as many");
      }
    }
    size_ = axes_.front().values.size();
    return;
  }
  size_ = 1;
  for (const SweepAxis& axis : axes_) {
    if (axis.values.size() > kMaxSweepPoints / size_) {
      ThrowGridError(axis.field, "the product grid would exceed " +
                                     std::to_string(kMaxSweepPoints) + " points");
    }
    size_ *= axis.values.size();
  }
}

SweepPoint SweepGrid::Point(std::size_t index) const {
  if (index >= size_) {
    throw std::out_of_range("SweepGrid::Point: index " + std::to_string(index) + " >= size " +
                            std::to_string(size_));
  }
  SweepPoint point;
  point.index = index;
  point.coordinates.resize(axes_.size());
  std::size_t rest = index;
  for (std::size_t a = axes_.size(); a-- > 0;) {  // the last axis varies fastest
    const std::size_t count = axes_[a].values.size();
    point.coordinates[a] = combination_ == SweepCombination::kZip ? index : rest % count;
    rest /= count;
  }
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    point.values.emplace_back(axes_[a].field, axes_[a].values[point.coordinates[a]]);
  }
  return point;
}

std::size_t SweepGrid::dimension() const {
  return combination_ == SweepCombination::kZip ? 1 : axes_.size();
}

std::string SweepGrid::Describe() const {
  std::string text = combination_ == SweepCombination::kZip ? "zip" : "product";
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    text += (a == 0 ? " " : " x ") + axes_[a].field + "=" + axes_[a].spec;
  }
  return text;
}

}  // namespace lookahead
