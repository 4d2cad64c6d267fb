#pragma once
// A TOML document as plain data with the source position of every value and key: the one place
// that includes toml++ (toml_document.cc), so that the readers of the case file's sections do
// not pay for its headers.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lookahead/cases/case_file_error.h"

namespace lookahead::cases_internal {

struct TomlMember;

/// One TOML value.
struct TomlNode {
  enum class Kind { kTable, kArray, kString, kInteger, kFloat, kBoolean, kDateTime };
  Kind kind = Kind::kTable;
  SourcePosition position;  ///< of the value (a table: its header or opening brace)
  std::string text;         ///< kString
  std::int64_t integer = 0; ///< kInteger
  double number = 0.0;      ///< kFloat (may be nan or inf: TOML allows them)
  bool boolean = false;     ///< kBoolean
  std::vector<TomlNode> items;  ///< kArray
  /// kTable: the keys in the order they appear in the file, with the key's own position.
  using Member = TomlMember;
  std::vector<TomlMember> members;
};

/// One key of a table and its value.
struct TomlMember {
  std::string key;
  SourcePosition key_position;
  TomlNode value;
};

/// "table", "array", "string", "integer", "float", "boolean", "date/time".
const char* KindName(TomlNode::Kind kind);

/// Parses TOML text (toml++).
/// @throws CaseFileError at the syntax error's position with toml++'s description.
TomlNode ParseTomlDocument(std::string_view text, const std::string& source_name);

}  // namespace lookahead::cases_internal
