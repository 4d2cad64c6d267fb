#pragma once
/// @file
/// The reproduction report written by run_all (results/REPORT.md): for each study its status,
/// figures and a table putting the paper's values (data/paper_values.csv) beside ours (read
/// from the study's summary.json), with a generated comparison and a short hand-written note.
///
/// data/paper_values.csv has the columns study, case, quantity, paper_value, source, note:
///   case      the case label in summary.json ("" for the summary's root);
///   quantity  a dotted key inside the case object, e.g. "metrics.error_integral" or
///             "metrics.final_output.0"; "" when the paper's statement has no number of ours
///             to compare with (shown as not compared);
///   paper_value  a number ("1.056", "1e21"), a boolean ("true", "false"), a bound ("> 0",
///             "< 1"), or a text for a qualitative statement ("tracks");
///   source    where the paper says it ("Fig. 5", "Sec. III.B");
///   note      one short hand-written line on the difference (no numbers of ours: those are
///             generated, so the report never states a number the run did not produce).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace lookahead {

/// One row of data/paper_values.csv.
struct PaperValue {
  std::string study;
  std::string case_label;
  std::string quantity;
  std::string paper_value;
  std::string source;
  std::string note;
};

/// Parses CSV text (RFC 4180: quoted fields with "" for a quote, commas and line breaks inside
/// quotes; "\n" or "\r\n" line ends) into rows of fields. A final line break is optional; empty
/// lines are skipped. @throws std::invalid_argument on an unterminated quoted field.
std::vector<std::vector<std::string>> ParseCsv(std::string_view text);

/// Reads data/paper_values.csv. @throws std::invalid_argument when the header is not
/// "study,case,quantity,paper_value,source,note" or a row has another number of fields;
/// std::runtime_error when the file cannot be read.
std::vector<PaperValue> ReadPaperValues(const std::filesystem::path& path);

/// The value at a dotted key inside `node` (array elements by index), or nullptr when absent.
const nlohmann::json* FindDotted(const nlohmann::json& node, const std::string& dotted);

/// The case object with this label in a summary (the root for an empty label), or nullptr.
const nlohmann::json* FindCase(const nlohmann::json& summary, const std::string& label);

/// A number as the report prints it: 6 significant digits ("1.13817", "9.02404e+20").
std::string FormatReportNumber(double value);

/// The generated comparison of one paper value with ours (`ours` may be nullptr: absent):
///   number vs number: "ours X; difference (ours - paper) / |paper| = +D%" (absolute
///     difference when the paper's value is 0);
///   boolean vs boolean: "ours true: agrees" / "ours false: disagrees";
///   bound vs number: "ours X: holds" / "ours X: does not hold";
///   text (qualitative): "ours X (qualitative statement)";
///   absent: "not in our summary", null: "ours null (not finite or not computed)".
std::string CompareWithPaper(const PaperValue& value, const nlohmann::json* ours);

/// What run_all knows about one study.
struct StudyRecord {
  enum class Status { kDone, kFailed, kMissing, kSkipped };
  std::string name;
  Status status = Status::kMissing;
  int exit_status = 0;          ///< of the child process (kDone: 0)
  double seconds = 0.0;         ///< wall time of the run
  std::string directory;        ///< the study's output directory relative to the report's
  std::optional<nlohmann::json> summary;  ///< its summary.json when it could be read
  std::vector<std::string> figures;  ///< PNG files relative to the report's directory
  std::string skip_reason;      ///< for kSkipped
};

/// Everything BuildReport prints in its header.
struct ReportContext {
  std::string version;
  std::string created_utc;
  std::string command_line;
  bool quick = false;
};

/// The Markdown text of REPORT.md: header, a status table of all studies, then one section per
/// study with its figures (the records' relative links to PNGs),
/// a table of our cases' main metrics, and the table of the paper's values beside ours.
std::string BuildReport(const std::vector<StudyRecord>& studies,
                        const std::vector<PaperValue>& paper_values,
                        const ReportContext& context);

/// The rows of paper_values that match nothing in the summary of a study that ran (their case
/// label is not in it, or the case has no such quantity), one line each: such a row would
/// compare nothing, so run_all fails on it.
std::vector<std::string> UnmatchedPaperRows(const std::vector<StudyRecord>& studies,
                                            const std::vector<PaperValue>& paper_values);

}  // namespace lookahead
