#pragma once
/// @file
/// The error of a bad case file: where (file, line, column of the offending TOML value or key,
/// 1-based as toml++ counts them) and which key, in the one shape
/// "FILE:LINE:COLUMN: key: message" that editors and compilers use.

#include <stdexcept>
#include <string>

namespace lookahead {

/// A place in a case file: 1-based line and column (0 when unknown, e.g. a key that is missing
/// from a file without any table).
struct SourcePosition {
  /// The line, 1-based; 0 when unknown.
  int line = 0;
  /// The column, 1-based; 0 when unknown.
  int column = 0;
};

/// std::invalid_argument, so that every existing handler (RunStudy: exit status 2, nothing
/// written) treats a bad file as a usage error.
class CaseFileError : public std::invalid_argument {
 public:
  /// what() is "<source>:<line>:<column>: <key>: <message>" (": <key>" left out when key is
  /// empty or the message begins with "<key> = ", as the settings schema's messages do;
  /// line and column left out when 0).
  CaseFileError(std::string source, SourcePosition position, std::string key,
                const std::string& message);

  /// The file name as given (CaseFile::source).
  const std::string& source() const { return source_; }
  /// Where in the file: the value's, else the key's or the table's position.
  SourcePosition position() const { return position_; }
  /// The dotted key, e.g. "plant.f[1]", "loop.step_size"; "" for a syntax error.
  const std::string& key() const { return key_; }
  /// The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  std::string source_;
  SourcePosition position_;
  std::string key_;
  std::string message_;
};

/// "FILE:LINE:COLUMN" (FILE alone when the line is 0).
std::string FormatSourceLocation(const std::string& source, SourcePosition position);

}  // namespace lookahead
