#pragma once
/// @file
/// The summary.json of a study: who made it, how it was called, and one object per case.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lookahead/core/types.h"

namespace lookahead {

/// value as a JSON number, or null when it is not finite (JSON has no NaN or infinity).
nlohmann::json NumberOrNull(double value);

/// A vector as a JSON array of numbers. Non-finite entries become null (JSON has no NaN or
/// infinity; nlohmann::json serialises a non-finite double as null).
nlohmann::json VectorToJson(const VectorConstRef& vector);

/// A matrix as a JSON array of rows (each an array of numbers); non-finite entries as null.
nlohmann::json MatrixToJson(const MatrixConstRef& matrix);

/// The current UTC time as ISO 8601 with seconds, e.g. "2024-05-01T12:34:56Z".
std::string CurrentUtcTimestamp();

/// The root object of a study's summary.json:
///   {"study": `<name>`, "tool": "lookahead", "version": LOOKAHEAD_VERSION (version.h),
///    "created_utc": `<ISO 8601>`, "command_line": [`<argv...>`], "cases": [`<case objects>`]}
/// plus any keys a study adds through root(). Non-finite doubles anywhere in the tree are
/// written as null (JSON has no NaN or infinity), so a reader must treat null metrics as
/// "not a number"; a study that needs to tell NaN from infinity stores a label beside it.
class JsonSummary {
 public:
  /// @param study the study's name (the executable's name, e.g. "figure2").
  /// @param command_line the program's arguments, argv[0] first (may be empty).
  explicit JsonSummary(std::string study, std::vector<std::string> command_line = {});

  /// Appends one case: an object with its parameters and metrics.
  /// @throws std::invalid_argument unless `case_object` is a JSON object.
  void AddCase(nlohmann::json case_object);

  /// The whole tree, for extra keys (e.g. root()["reference"] = ...).
  nlohmann::json& root() { return root_; }
  /// The whole tree, read-only.
  const nlohmann::json& root() const { return root_; }
  /// The cases so far.
  const nlohmann::json& cases() const { return root_.at("cases"); }

  /// The text written by Write: 2-space indentation, a final newline, invalid UTF-8 in strings
  /// replaced by U+FFFD rather than throwing.
  std::string Dump() const;
  /// Writes Dump() to `path` atomically (see WriteFileAtomically).
  void Write(const std::filesystem::path& path) const;

 private:
  nlohmann::json root_;
};

}  // namespace lookahead
