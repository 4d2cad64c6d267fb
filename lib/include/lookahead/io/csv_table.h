#pragma once
/// @file
/// A table of named columns written as CSV (RFC 4180 quoting) for pandas, gnuplot or a
/// spreadsheet.

#include <cstddef>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace lookahead {

/// Formats a double for CSV and JSON-free text output: the shortest decimal that round-trips
/// to the same double (std::to_chars; e.g. "0.1", "100", "5e-324", "-0"), and "nan", "inf",
/// "-inf" for the non-finite values (the spellings pandas.read_csv and numpy parse).
std::string FormatCsvNumber(double value);

/// One cell: a number or a text (a label column such as the integrator name).
using CsvCell = std::variant<double, std::string>;

/// A table with a fixed header and rows of numbers or labels, rendered as CSV with a header
/// row, comma separated, "\n" line ends. Numbers use FormatCsvNumber; texts (and header names)
/// are quoted when they contain a comma, a double quote, a line break or leading/trailing
/// blanks, with embedded quotes doubled.
class CsvTable {
 public:
  /// @throws std::invalid_argument if the header is empty or a name is empty or repeated.
  explicit CsvTable(std::vector<std::string> header);

  /// A table from equally long columns, e.g. FromColumns({"t", "y"}, {t, y}).
  /// @throws std::invalid_argument if the counts differ or the columns differ in length.
  static CsvTable FromColumns(std::vector<std::string> header,
                              const std::vector<std::vector<double>>& columns);

  /// Appends a row of numbers. @throws std::invalid_argument unless row.size() == columns().
  void AddRow(const std::vector<double>& row);
  /// Appends a row mixing numbers and texts, e.g. AddMixedRow({"rk4", 0.01, 3.2e-9}).
  /// @throws std::invalid_argument unless row.size() == columns().
  void AddMixedRow(std::vector<CsvCell> row);

  /// The column names.
  const std::vector<std::string>& header() const { return header_; }
  /// The number of columns.
  std::size_t columns() const { return header_.size(); }
  /// The number of rows after the header.
  std::size_t rows() const { return rows_.size(); }
  /// The cell at (row, column); @throws std::out_of_range.
  const CsvCell& cell(std::size_t row, std::size_t column) const;

  /// The whole table as CSV text, header row first, each line ending in "\n".
  std::string ToCsv() const;
  /// Writes ToCsv() to `path` atomically (see WriteFileAtomically).
  void WriteCsv(const std::filesystem::path& path) const;

 private:
  void CheckRowSize(std::size_t size) const;

  std::vector<std::string> header_;
  std::vector<std::vector<CsvCell>> rows_;
};

}  // namespace lookahead
