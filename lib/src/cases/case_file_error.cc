#include "lookahead/cases/case_file_error.h"

namespace lookahead {

std::string FormatSourceLocation(const std::string& source, SourcePosition position) {
  if (position.line <= 0) return source;
  return source + ":" + std::to_string(position.line) + ":" + std::to_string(position.column);
}

namespace {

std::string ErrorText(const std::string& source, SourcePosition position, const std::string& key,
                      const std::string& message) {
  std::string text = FormatSourceLocation(source, position) + ": ";
  // A message that begins with its key (the settings schema's "controller.alpha = -1: ...")
  // names it already.
  if (!key.empty() && message.rfind(key + " = ", 0) != 0) text += key + ": ";
  return text + message;
}

}  // namespace

CaseFileError::CaseFileError(std::string source, SourcePosition position, std::string key,
                             const std::string& message)
    : std::invalid_argument(ErrorText(source, position, key, message)),
      source_(std::move(source)),
      position_(position),
      key_(std::move(key)),
      message_(message) {}

}  // namespace lookahead
