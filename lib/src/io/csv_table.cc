#include "lookahead/io/csv_table.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "lookahead/core/validation.h"
#include "lookahead/io/atomic_file.h"

namespace lookahead {
namespace {

constexpr const char* kCsvTableContext = "CsvTable";

bool NeedsQuoting(const std::string& text) {
  if (text.empty()) return false;
  if (text.find_first_of(",\"\r\n") != std::string::npos) return true;
  return text.front() == ' ' || text.back() == ' ' || text.front() == '\t' || text.back() == '\t';
}

void AppendText(std::string& out, const std::string& text) {
  if (!NeedsQuoting(text)) {
    out += text;
    return;
  }
  out += '"';
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

std::string FormatCsvNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0.0 ? "inf" : "-inf";
  // std::to_chars without a precision gives the shortest representation that round-trips;
  // unlike a precision loop over std::stod it handles subnormals and prints 100 as "100".
  char buffer[64];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (result.ec != std::errc()) throw std::logic_error("FormatCsvNumber: to_chars failed");
  return std::string(buffer, result.ptr);
}

CsvTable::CsvTable(std::vector<std::string> header) : header_(std::move(header)) {
  if (header_.empty()) ThrowInvalidArgument(kCsvTableContext, "header size", "0", ">= 1");
  std::unordered_set<std::string> seen;
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i].empty()) {
      ThrowInvalidArgument(kCsvTableContext, "header[" + std::to_string(i) + "]", "\"\"",
                           "non-empty");
    }
    if (!seen.insert(header_[i]).second) {
      ThrowInvalidArgument(kCsvTableContext, "header[" + std::to_string(i) + "]",
                           "\"" + header_[i] + "\"", "unique (repeated column name)");
    }
  }
}

CsvTable CsvTable::FromColumns(std::vector<std::string> header,
                               const std::vector<std::vector<double>>& columns) {
  CsvTable table(std::move(header));
  RequireDimension(kCsvTableContext, "columns", static_cast<Eigen::Index>(columns.size()),
                   static_cast<Eigen::Index>(table.columns()));
  const std::size_t length = columns.front().size();
  for (std::size_t j = 1; j < columns.size(); ++j) {
    RequireDimension(kCsvTableContext, "column " + table.header_[j],
                     static_cast<Eigen::Index>(columns[j].size()),
                     static_cast<Eigen::Index>(length));
  }
  table.rows_.reserve(length);
  std::vector<double> row(columns.size());
  for (std::size_t i = 0; i < length; ++i) {
    for (std::size_t j = 0; j < columns.size(); ++j) row[j] = columns[j][i];
    table.AddRow(row);
  }
  return table;
}

void CsvTable::CheckRowSize(std::size_t size) const {
  RequireDimension(kCsvTableContext, "row", static_cast<Eigen::Index>(size),
                   static_cast<Eigen::Index>(header_.size()));
}

void CsvTable::AddRow(const std::vector<double>& row) {
  CheckRowSize(row.size());
  rows_.emplace_back(row.begin(), row.end());
}

void CsvTable::AddMixedRow(std::vector<CsvCell> row) {
  CheckRowSize(row.size());
  rows_.push_back(std::move(row));
}

const CsvCell& CsvTable::cell(std::size_t row, std::size_t column) const {
  return rows_.at(row).at(column);
}

std::string CsvTable::ToCsv() const {
  std::string out;
  for (std::size_t j = 0; j < header_.size(); ++j) {
    if (j > 0) out += ',';
    AppendText(out, header_[j]);
  }
  out += '\n';
  for (const std::vector<CsvCell>& row : rows_) {
    for (std::size_t j = 0; j < row.size(); ++j) {
      if (j > 0) out += ',';
      if (const double* number = std::get_if<double>(&row[j])) {
        out += FormatCsvNumber(*number);
      } else {
        AppendText(out, std::get<std::string>(row[j]));
      }
    }
    out += '\n';
  }
  return out;
}

void CsvTable::WriteCsv(const std::filesystem::path& path) const {
  WriteFileAtomically(path, ToCsv());
}

}  // namespace lookahead
