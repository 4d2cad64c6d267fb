#pragma once
/// @file
/// The listing of a run's output directory in its summary.json (JsonSummary): "tool" and
/// "study" say which program wrote the directory, "outputs": {"files": [...]} every file in it
/// (summary.json included). A directory is replaced whole by the next run of the same program
/// only when it is exactly such a listing, so a folder of someone's own files is never deleted.

#include <filesystem>
#include <string>
#include <vector>

namespace lookahead {

/// The name of the file that owns and lists an output directory.
inline constexpr const char* kOutputSummaryName = "summary.json";

/// Every regular file under `dir` (recursively), relative to it with '/' separators, sorted.
std::vector<std::string> FilesUnder(const std::filesystem::path& dir);

/// Why the existing directory `dir` may not be replaced whole by a run of `program`, or "" when
/// it may: it is empty, or its summary.json is a JSON object with "tool": "lookahead",
/// "study": `program` and an "outputs": {"files": [...]} that lists every file under `dir`,
/// which holds nothing but those files and directories. The reason names what is wrong, e.g.
/// "it holds notes.txt, which its summary.json does not list".
std::string WhyNotReplaceableOutput(const std::filesystem::path& dir, const std::string& program);

/// Adds `file` (a path relative to `dir`) to dir/summary.json's "outputs"."files", kept sorted
/// and without duplicates, and rewrites summary.json atomically: for a file put into a finished
/// run's directory by another program (run_all's stdout.txt).
/// @throws std::runtime_error when summary.json cannot be read as a JSON object or written.
void ListOutputFile(const std::filesystem::path& dir, const std::string& file);

/// Completes dir/summary.json's "outputs" after a run wrote `dir`: "files" (every file under it,
/// summary.json included: FilesUnder) and, when the run gave none, "figures" (every PNG with
/// its SVG beside it: {"png": ..., "svg": ...}), so that a reader such as run_all never has to
/// look at the directory. Does nothing when there is no summary.json.
/// @param dir the run's output directory.
/// @throws std::runtime_error when summary.json is not JSON or cannot be rewritten.
void ListRunOutputs(const std::filesystem::path& dir);

}  // namespace lookahead
