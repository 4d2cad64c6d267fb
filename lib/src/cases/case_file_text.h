#pragma once
// Reads the text of a case file with its limits: a regular file (never a directory, device or
// FIFO) of at most kMaxCaseFileBytes, refused before anything is read beyond that.

#include <filesystem>
#include <string>

namespace lookahead::cases_internal {

/// The bytes of the case file at path (named by the path as given in messages).
/// @throws CaseFileError (position 0:0): missing or unreadable, a directory, not a regular
///   file, or larger than kMaxCaseFileBytes.
std::string ReadCaseFileText(const std::filesystem::path& path);

/// @throws CaseFileError when text is larger than kMaxCaseFileBytes.
void CheckCaseTextSize(std::size_t bytes, const std::string& source_name);

}  // namespace lookahead::cases_internal
