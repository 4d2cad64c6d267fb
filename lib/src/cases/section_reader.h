#pragma once
// Reads one table of a case file: every value with its type and dimension checked, every key
// that was read remembered, so that Finish() can refuse the keys nobody read (a misspelt key is
// an error, never ignored). Failures are CaseFileError at the value's (or the key's, or the
// table's) position with the dotted key.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "lookahead/cases/case_file_error.h"
#include "lookahead/core/types.h"
#include "toml_document.h"

namespace lookahead::cases_internal {

/// Where each key read from the file is: dotted key -> position of its value.
using PositionLog = std::map<std::string, SourcePosition>;

class SectionReader {
 public:
  /// @param table a kTable node that outlives the reader. @param path its dotted key ("" for the
  /// document). @param source the file name for messages. @param log optional, filled as keys
  /// are read.
  SectionReader(const TomlNode& table, std::string path, std::string source, PositionLog* log);

  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }
  SourcePosition position() const { return table_->position; }
  /// "plant.A" for key "A" of the table "plant".
  std::string KeyPath(const std::string& key) const;

  bool Has(const std::string& key) const;
  /// The value, marked as read; nullptr when absent.
  const TomlNode* Find(const std::string& key);
  /// The value, marked as read. @throws CaseFileError "missing required key" at the table.
  const TomlNode& Require(const std::string& key);

  /// A finite number (TOML integer or float).
  double Number(const std::string& key);
  double Number(const std::string& key, double fallback);
  std::optional<double> OptionalNumber(const std::string& key);
  /// An integer in [min, max].
  std::optional<int> OptionalInteger(const std::string& key, int min, int max);
  std::optional<long> OptionalLong(const std::string& key, long min, long max);
  std::string String(const std::string& key);
  std::optional<std::string> OptionalString(const std::string& key);
  /// A string among `valid` (refused with the valid ones listed).
  std::string Choice(const std::string& key, const std::vector<std::string>& valid);
  std::optional<std::string> OptionalChoice(const std::string& key,
                                            const std::vector<std::string>& valid);
  std::optional<bool> OptionalBoolean(const std::string& key);
  /// An array of finite numbers; of `size` entries when size >= 0, non-empty otherwise.
  Vector VectorOf(const std::string& key, int size = -1);
  std::optional<Vector> OptionalVector(const std::string& key, int size = -1);
  /// A number stands for `size` equal entries, an array must have `size` entries.
  Vector NumberOrVector(const std::string& key, int size);
  /// An array of rows, each an array of finite numbers; `rows` / `cols` checked when >= 0.
  Matrix MatrixOf(const std::string& key, int rows = -1, int cols = -1);
  std::optional<Matrix> OptionalMatrix(const std::string& key, int rows = -1, int cols = -1);
  /// A non-empty array of strings.
  std::vector<std::string> Strings(const std::string& key);
  /// The sub-table `key`; nullopt when absent. @throws CaseFileError when it is not a table.
  std::optional<SectionReader> OptionalTable(const std::string& key);
  SectionReader Table(const std::string& key);
  /// An array of tables (TOML [[key]] or an array of inline tables), non-empty.
  std::vector<SectionReader> Tables(const std::string& key);

  /// @throws CaseFileError at the first key that was never read: "unknown key" with the known
  /// ones (`known`, the keys this table may hold) listed.
  void Finish(const std::vector<std::string>& known) const;

  /// @throws CaseFileError at `node` naming `key` (a path relative to this table, e.g. "f[1]").
  [[noreturn]] void Fail(const TomlNode& node, const std::string& key,
                         const std::string& message) const;
  /// At the value of `key` when present, else at the table.
  [[noreturn]] void FailAt(const std::string& key, const std::string& message) const;
  /// Refuses `key` when present: "not read <why>" (a setting that this case cannot take).
  void Refuse(const std::string& key, const std::string& why) const;

 private:
  const TomlNode::Member* Member(const std::string& key) const;
  double NumberAt(const TomlNode& node, const std::string& key) const;
  Vector VectorAt(const TomlNode& node, const std::string& key, int size) const;
  void Log(const std::string& key, const TomlNode& node);

  const TomlNode* table_;
  std::string path_;
  std::string source_;
  PositionLog* log_;
  std::vector<std::string> read_;
};

}  // namespace lookahead::cases_internal
