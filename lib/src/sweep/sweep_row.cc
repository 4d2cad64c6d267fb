#include "lookahead/sweep/sweep_row.h"

#include <charconv>
#include <stdexcept>
#include <system_error>

#include "lookahead/sweep/sweep_grid.h"

namespace lookahead {
namespace {

std::string OneLineReason(const std::string& reason) {
  std::string text = reason.substr(0, kMaxSweepReasonLength);
  for (char& ch : text) {
    if (ch == '\n' || ch == '\r' || ch == '\t') ch = ' ';
  }
  if (reason.size() > kMaxSweepReasonLength) text += "...";
  return text;
}

[[noreturn]] void ThrowBadRow(const std::string& text, const std::string& what) {
  throw std::invalid_argument("Invalid sweep row \"" + text.substr(0, 80) + "\": " + what);
}

}  // namespace

std::string EncodeSweepRow(const SweepRow& row) {
  std::string text = std::to_string(row.index) + "\t" + row.status;
  for (double value : row.values) text += "\t" + FormatSweepNumber(value);
  text += "\t" + OneLineReason(row.reason);
  return text;
}

bool SweepRowStoppedEarly(const std::string& status) {
  return status == kSweepDiverged || status == kSweepSolverFailure ||
         status == kSweepSingularJacobian;
}

SweepRow DecodeSweepRow(const std::string& text, std::size_t value_count) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  // index, status, the values, then the reason (which holds no tab).
  while (fields.size() < value_count + 3) {
    const std::size_t stop = text.find('\t', start);
    if (fields.size() == value_count + 2) {
      if (stop != std::string::npos) ThrowBadRow(text, "more fields than values");
      fields.push_back(text.substr(start));
      break;
    }
    if (stop == std::string::npos) ThrowBadRow(text, "fewer fields than values");
    fields.push_back(text.substr(start, stop - start));
    start = stop + 1;
  }
  SweepRow row;
  const char* end = fields[0].data() + fields[0].size();
  const auto [stop, error] = std::from_chars(fields[0].data(), end, row.index);
  if (fields[0].empty() || error != std::errc() || stop != end) ThrowBadRow(text, "bad index");
  row.status = fields[1];
  if (row.status != kSweepOk && !SweepRowStoppedEarly(row.status) && row.status != kSweepFailed &&
      row.status != kSweepInterrupted) {
    ThrowBadRow(text, "unknown status");
  }
  for (std::size_t i = 0; i < value_count; ++i) {
    const std::string& field = fields[2 + i];
    double value = 0.0;
    const char* value_end = field.data() + field.size();
    const auto parsed = std::from_chars(field.data(), value_end, value);
    if (field.empty() || parsed.ec != std::errc() || parsed.ptr != value_end) {
      ThrowBadRow(text, "bad value \"" + field + "\"");
    }
    row.values.push_back(value);
  }
  row.reason = fields[value_count + 2];
  return row;
}

}  // namespace lookahead
