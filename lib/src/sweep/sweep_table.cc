#include "lookahead/sweep/sweep_table.h"

#include <stdexcept>

#include "lookahead/io/atomic_file.h"

namespace lookahead {
namespace {

// A CSV field: quoted when it holds a comma, a quote or a line break, or always (reasons).
std::string CsvField(const std::string& text, bool always_quote) {
  if (text.empty()) return text;
  if (!always_quote && text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) {
    if (ch == '"') quoted += '"';
    quoted += ch;
  }
  return quoted + "\"";
}

}  // namespace

std::string SweepCsvText(const SweepGrid& grid, const std::vector<std::string>& columns,
                         const std::vector<SweepRow>& rows) {
  if (rows.size() != grid.size()) {
    throw std::invalid_argument("SweepCsvText: " + std::to_string(rows.size()) + " rows for " +
                                std::to_string(grid.size()) + " grid points");
  }
  std::string text = "index";
  for (const SweepAxis& axis : grid.axes()) text += "," + CsvField(axis.field, false);
  text += ",status";
  for (const std::string& column : columns) text += "," + CsvField(column, false);
  text += ",reason\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SweepRow& row = rows[i];
    if (row.index != i || row.values.size() != columns.size()) {
      throw std::invalid_argument("SweepCsvText: row " + std::to_string(i) + " has index " +
                                  std::to_string(row.index) + " and " +
                                  std::to_string(row.values.size()) + " values; expected " +
                                  std::to_string(columns.size()));
    }
    text += std::to_string(i);
    const SweepPoint point = grid.Point(i);
    for (const auto& field_value : point.values) {
      text += "," + CsvField(field_value.second.text, false);
    }
    text += "," + row.status;
    for (double value : row.values) text += "," + FormatSweepNumber(value);
    text += "," + CsvField(row.reason, true) + "\n";
  }
  return text;
}

void WriteSweepCsv(const std::filesystem::path& path, const SweepGrid& grid,
                   const std::vector<std::string>& columns, const std::vector<SweepRow>& rows) {
  WriteFileAtomically(path, SweepCsvText(grid, columns, rows));
}

}  // namespace lookahead
