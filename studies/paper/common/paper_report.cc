#include "paper/common/paper_report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "lookahead/core/validation.h"

namespace lookahead {

namespace {

const std::vector<std::string> kHeader{"study", "case", "quantity", "paper_value", "source",
                                       "note"};

std::string Trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t");
  return text.substr(begin, end - begin + 1);
}

// A whole-string number (strtod must consume everything but blanks).
std::optional<double> ParseNumber(const std::string& text) {
  const std::string trimmed = Trim(text);
  if (trimmed.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(trimmed.c_str(), &end);
  if (end != trimmed.c_str() + trimmed.size()) return std::nullopt;
  return value;
}

// Markdown table cell: pipes escaped, line breaks as spaces.
std::string Cell(const std::string& text) {
  std::string cell;
  for (char ch : text) {
    if (ch == '|') {
      cell += "\\|";
    } else if (ch == '\n' || ch == '\r') {
      cell += ' ';
    } else {
      cell += ch;
    }
  }
  return cell;
}

std::string JsonText(const nlohmann::json& value) {
  if (value.is_number()) return FormatReportNumber(value.get<double>());
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_null()) return "null";
  if (value.is_array() && value.size() == 1) return JsonText(value[0]);
  return value.dump();
}

std::string Percent(double fraction) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%+.3g%%", 100.0 * fraction);
  return buffer;
}

std::string StatusText(const StudyRecord& record) {
  switch (record.status) {
    case StudyRecord::Status::kDone:
      return "done";
    case StudyRecord::Status::kFailed:
      return "FAILED (exit status " + std::to_string(record.exit_status) + ")";
    case StudyRecord::Status::kMissing:
      return "MISSING (no executable in the build directory)";
    case StudyRecord::Status::kSkipped:
      return "skipped (" + record.skip_reason + ")";
  }
  return "";
}

// The main metrics of closed-loop cases, when the summary has them.
void AppendCaseTable(std::ostringstream& out, const nlohmann::json& summary) {
  if (!summary.contains("cases") || !summary["cases"].is_array()) return;
  std::vector<const nlohmann::json*> cases;
  for (const nlohmann::json& c : summary["cases"]) {
    if (c.contains("metrics") && c["metrics"].contains("error_integral")) cases.push_back(&c);
  }
  if (cases.empty()) {
    out << "Our run: " << summary["cases"].size() << " cases (see summary.json).\n\n";
    return;
  }
  const std::vector<std::pair<std::string, std::string>> columns{
      {"metrics.error_integral", "E over window"},
      {"metrics.error_window", "window (s)"},
      {"metrics.mean_abs_error", "mean abs error"},
      {"metrics.max_abs_output", "max abs y"},
      {"metrics.final_output.0", "final y"},
      {"metrics.diverged", "diverged"},
      {"metrics.peak_abs_input", "peak abs u"},
      {"metrics.peak_abs_input_rate", "peak abs u'"},
      {"metrics.spectral_radius", "spectral radius"},
      {"metrics.implied_growth_rate", "ln(radius)/dt (1/s)"},
      {"metrics.envelope_growth_rate", "envelope rate (1/s)"},
      {"metrics.box_violation", "box violation"},
      {"metrics.compute_per_step.median_cpu_us", "CPU per step median (us)"},
      {"metrics.compute_per_step.p95_cpu_us", "p95 (us)"},
      {"metrics.compute_per_step.p99_cpu_us", "p99 (us)"},
      {"metrics.compute_per_step.max_cpu_us", "max (us)"},
      {"metrics.mean_ipopt_iterations", "IPOPT iterations per step"},
      {"metrics.failures", "failed solves"}};
  std::vector<std::pair<std::string, std::string>> shown;
  for (const auto& column : columns) {
    for (const nlohmann::json* c : cases) {
      if (FindDotted(*c, column.first)) {
        shown.push_back(column);
        break;
      }
    }
  }
  out << "Our cases:\n\n| case |";
  for (const auto& column : shown) out << " " << column.second << " |";
  out << "\n| --- |";
  for (std::size_t i = 0; i < shown.size(); ++i) out << " ---: |";
  out << "\n";
  for (const nlohmann::json* c : cases) {
    out << "| " << Cell(c->value("label", "")) << " |";
    for (const auto& column : shown) {
      const nlohmann::json* value = FindDotted(*c, column.first);
      std::string text = value ? JsonText(*value) : "";
      if (value && value->is_array() && value->size() == 2) {
        text = JsonText((*value)[0]) + " to " + JsonText((*value)[1]);
      }
      out << " " << Cell(text) << " |";
    }
    out << "\n";
  }
  out << "\n";
}

}  // namespace

std::vector<std::vector<std::string>> ParseCsv(std::string_view text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  bool field_started = false;
  auto end_row = [&] {
    if (field_started || !row.empty()) {
      row.push_back(field);
      rows.push_back(row);
    }
    row.clear();
    field.clear();
    field_started = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += ch;
      }
    } else if (ch == '"') {
      quoted = true;
      field_started = true;
    } else if (ch == ',') {
      row.push_back(field);
      field.clear();
      field_started = true;
    } else if (ch == '\n') {
      end_row();
    } else if (ch == '\r') {
      // "\r\n": the '\n' ends the row.
    } else {
      field += ch;
      field_started = true;
    }
  }
  if (quoted) ThrowInvalidArgument("CSV", "quoted field", "unterminated", "closed by a quote");
  end_row();
  return rows;
}

std::vector<PaperValue> ReadPaperValues(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream text;
  text << file.rdbuf();
  const auto rows = ParseCsv(text.str());
  if (rows.empty() || rows.front() != kHeader) {
    ThrowInvalidArgument("paper values " + path.string(), "header",
                         rows.empty() ? "empty" : "other",
                         "study,case,quantity,paper_value,source,note");
  }
  std::vector<PaperValue> values;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (r.size() != kHeader.size()) {
      ThrowInvalidArgument("paper values " + path.string(), "row " + std::to_string(i + 1),
                           std::to_string(r.size()) + " fields", "6 fields");
    }
    values.push_back({r[0], r[1], r[2], r[3], r[4], r[5]});
  }
  return values;
}

const nlohmann::json* FindDotted(const nlohmann::json& node, const std::string& dotted) {
  const nlohmann::json* current = &node;
  std::stringstream path(dotted);
  std::string part;
  while (std::getline(path, part, '.')) {
    if (current->is_array()) {
      const auto index = ParseNumber(part);
      if (!index || *index < 0 || *index >= static_cast<double>(current->size())) return nullptr;
      current = &(*current)[static_cast<std::size_t>(*index)];
    } else if (current->is_object() && current->contains(part)) {
      current = &(*current)[part];
    } else {
      return nullptr;
    }
  }
  return current;
}

const nlohmann::json* FindCase(const nlohmann::json& summary, const std::string& label) {
  if (label.empty()) return &summary;
  if (!summary.contains("cases") || !summary["cases"].is_array()) return nullptr;
  for (const nlohmann::json& c : summary["cases"]) {
    if (c.is_object() && c.value("label", "") == label) return &c;
  }
  return nullptr;
}

std::string FormatReportNumber(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string CompareWithPaper(const PaperValue& value, const nlohmann::json* ours_pointer) {
  if (Trim(value.quantity).empty()) return "not compared (no quantity of ours for this)";
  if (!ours_pointer) return "not in our summary";
  const nlohmann::json& ours = ours_pointer->is_array() && ours_pointer->size() == 1
                                   ? (*ours_pointer)[0]
                                   : *ours_pointer;
  if (ours.is_null()) return "ours null (not finite or not computed)";
  const std::string paper = Trim(value.paper_value);
  const std::string ours_text = "ours " + JsonText(ours);
  if (paper == "true" || paper == "false") {
    if (!ours.is_boolean()) return ours_text + " (not a boolean)";
    return ours_text + ((ours.get<bool>() == (paper == "true")) ? ": agrees" : ": disagrees");
  }
  if (!paper.empty() && (paper[0] == '>' || paper[0] == '<')) {
    const auto bound = ParseNumber(paper.substr(1));
    if (bound && ours.is_number()) {
      const double x = ours.get<double>();
      const bool holds = paper[0] == '>' ? x > *bound : x < *bound;
      return ours_text + (holds ? ": holds" : ": does not hold");
    }
  }
  const auto paper_number = ParseNumber(paper);
  if (paper_number && ours.is_number()) {
    const double x = ours.get<double>();
    if (*paper_number == 0.0) {
      return ours_text + "; difference ours - paper = " + FormatReportNumber(x - *paper_number);
    }
    return ours_text + "; difference (ours - paper) / |paper| = " +
           Percent((x - *paper_number) / std::abs(*paper_number));
  }
  return ours_text + " (qualitative statement)";
}

std::vector<std::string> UnmatchedPaperRows(const std::vector<StudyRecord>& studies,
                                            const std::vector<PaperValue>& paper_values) {
  std::vector<std::string> unmatched;
  for (const StudyRecord& record : studies) {
    if (!record.summary) continue;
    for (const PaperValue& value : paper_values) {
      if (value.study != record.name) continue;
      const nlohmann::json* c = FindCase(*record.summary, value.case_label);
      const bool found =
          c && (Trim(value.quantity).empty() || FindDotted(*c, value.quantity) != nullptr);
      if (!found) {
        unmatched.push_back(value.study + ": case \"" + value.case_label + "\" " +
                            (c ? "has no " + value.quantity : std::string("not in the summary")));
      }
    }
  }
  return unmatched;
}

std::string BuildReport(const std::vector<StudyRecord>& studies,
                        const std::vector<PaperValue>& paper_values,
                        const ReportContext& context) {
  std::ostringstream out;
  out << "# Reproduction report: Wardi et al., lookahead simulation (Section III)\n\n";
  out << "Generated by `run_all` (lookahead " << context.version << ") at "
      << context.created_utc << (context.quick ? ", **--quick mode: shortened runs**" : "")
      << ".\nCommand: `" << context.command_line << "`\n\n";
  out << "Every number in the \"ours\" columns is read from the study's `summary.json` of this "
         "run; the paper's values come from `data/paper_values.csv`, whose notes are the only "
         "hand-written text.\n\n";
  out << "| study | status | time (s) |\n| --- | --- | ---: |\n";
  for (const StudyRecord& record : studies) {
    out << "| [" << record.name << "](#" << record.name << ") | " << Cell(StatusText(record))
        << " | "
        << (record.status == StudyRecord::Status::kDone ||
                    record.status == StudyRecord::Status::kFailed
                ? FormatReportNumber(record.seconds)
                : "")
        << " |\n";
  }
  out << "\n";

  std::set<std::string> known;
  for (const StudyRecord& record : studies) {
    known.insert(record.name);
    out << "## " << record.name << "\n\n";
    out << "Status: " << StatusText(record) << ".";
    if (!record.directory.empty() && record.status != StudyRecord::Status::kMissing &&
        record.status != StudyRecord::Status::kSkipped) {
      out << " Outputs: [" << record.directory << "/](" << record.directory << "/).";
    }
    out << "\n\n";
    for (const std::string& figure : record.figures) {
      out << "![" << record.name << ": " << std::filesystem::path(figure).stem().string() << "]("
          << figure << ")\n\n";
    }
    if (record.summary) AppendCaseTable(out, *record.summary);

    std::vector<const PaperValue*> rows;
    for (const PaperValue& value : paper_values) {
      if (value.study == record.name) rows.push_back(&value);
    }
    if (rows.empty()) continue;
    out << "The paper beside ours:\n\n"
           "| case | quantity | paper | source | ours, compared | note |\n"
           "| --- | --- | --- | --- | --- | --- |\n";
    for (const PaperValue* value : rows) {
      std::string comparison;
      if (!record.summary) {
        comparison = "no run (" + StatusText(record) + ")";
      } else {
        const nlohmann::json* c = FindCase(*record.summary, value->case_label);
        comparison = c ? CompareWithPaper(*value, value->quantity.empty()
                                                      ? nullptr
                                                      : FindDotted(*c, value->quantity))
                       : "case not in our summary";
        if (c && value->quantity.empty()) comparison = CompareWithPaper(*value, nullptr);
      }
      out << "| " << Cell(value->case_label.empty() ? "(all)" : value->case_label) << " | `"
          << Cell(value->quantity.empty() ? "-" : value->quantity) << "` | "
          << Cell(value->paper_value) << " | " << Cell(value->source) << " | " << Cell(comparison)
          << " | " << Cell(value->note) << " |\n";
    }
    out << "\n";
  }
  std::vector<const PaperValue*> orphans;
  for (const PaperValue& value : paper_values) {
    if (!known.count(value.study)) orphans.push_back(&value);
  }
  if (!orphans.empty()) {
    out << "## Paper values of studies not run\n\n| study | case | quantity | paper | source |\n"
           "| --- | --- | --- | --- | --- |\n";
    for (const PaperValue* value : orphans) {
      out << "| " << Cell(value->study) << " | " << Cell(value->case_label) << " | "
          << Cell(value->quantity) << " | " << Cell(value->paper_value) << " | "
          << Cell(value->source) << " |\n";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace lookahead
