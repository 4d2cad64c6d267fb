#include "lookahead/io/output_listing.h"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "lookahead/io/atomic_file.h"

namespace lookahead {
namespace {

// summary.json of `dir` as JSON, or a discarded value when it is missing or not JSON.
nlohmann::json ReadOutputSummary(const std::filesystem::path& dir) {
  std::ifstream file(dir / kOutputSummaryName);
  if (!file) return nlohmann::json(nlohmann::json::value_t::discarded);
  return nlohmann::json::parse(file, nullptr, /*allow_exceptions=*/false);
}

bool IsStringField(const nlohmann::json& object, const char* key, const std::string& value) {
  const auto found = object.find(key);
  return found != object.end() && found->is_string() && found->get<std::string>() == value;
}

// outputs.files as sorted strings; false when it is not an array of strings.
bool ListedFiles(const nlohmann::json& summary, std::vector<std::string>& files) {
  const auto outputs = summary.find("outputs");
  if (outputs == summary.end() || !outputs->is_object()) return false;
  const auto listed = outputs->find("files");
  if (listed == outputs->end() || !listed->is_array()) return false;
  for (const nlohmann::json& file : *listed) {
    if (!file.is_string()) return false;
    files.push_back(file.get<std::string>());
  }
  std::sort(files.begin(), files.end());
  return true;
}

// The first entry under `dir` that is neither a listed regular file nor a directory, or "".
std::string UnlistedEntry(const std::filesystem::path& dir, const std::vector<std::string>& files) {
  std::error_code error;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
    const auto status = it->symlink_status(error);
    const std::string name = std::filesystem::relative(it->path(), dir).generic_string();
    if (std::filesystem::is_directory(status)) continue;
    if (!std::filesystem::is_regular_file(status)) return name + ", which is not a regular file";
    if (!std::binary_search(files.begin(), files.end(), name)) {
      return name + ", which its " + std::string(kOutputSummaryName) + " does not list";
    }
  }
  if (error) return "an entry that cannot be read (" + error.message() + ")";
  return "";
}

}  // namespace

std::vector<std::string> FilesUnder(const std::filesystem::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      files.push_back(std::filesystem::relative(entry.path(), dir).generic_string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string WhyNotReplaceableOutput(const std::filesystem::path& dir, const std::string& program) {
  std::error_code error;
  if (std::filesystem::is_empty(dir, error) && !error) return "";
  const std::string summary_name = kOutputSummaryName;
  if (!std::filesystem::exists(dir / summary_name, error)) {
    return "it holds files but no " + summary_name;
  }
  const nlohmann::json summary = ReadOutputSummary(dir);
  if (summary.is_discarded() || !summary.is_object()) {
    return "its " + summary_name + " is not a JSON object written by a lookahead program";
  }
  if (!IsStringField(summary, "tool", "lookahead") || !IsStringField(summary, "study", program)) {
    return "its " + summary_name + " is not one of " + program + "'s (tool = " +
           summary.value("tool", nlohmann::json()).dump() +
           ", study = " + summary.value("study", nlohmann::json()).dump() + ")";
  }
  std::vector<std::string> files;
  if (!ListedFiles(summary, files)) {
    return "its " + summary_name + " has no outputs.files listing the files";
  }
  const std::string unlisted = UnlistedEntry(dir, files);
  return unlisted.empty() ? "" : "it holds " + unlisted;
}

void ListOutputFile(const std::filesystem::path& dir, const std::string& file) {
  nlohmann::json summary = ReadOutputSummary(dir);
  if (summary.is_discarded() || !summary.is_object()) {
    throw std::runtime_error("Cannot list " + file + " in " + (dir / kOutputSummaryName).string() +
                             ": not a JSON object");
  }
  nlohmann::json& outputs = summary["outputs"];
  if (!outputs.is_object()) outputs = nlohmann::json::object();
  std::vector<std::string> files;
  if (outputs.contains("files") && outputs["files"].is_array()) {
    for (const nlohmann::json& listed : outputs["files"]) {
      if (listed.is_string()) files.push_back(listed.get<std::string>());
    }
  }
  if (std::find(files.begin(), files.end(), file) == files.end()) files.push_back(file);
  std::sort(files.begin(), files.end());
  outputs["files"] = files;
  WriteFileAtomically(dir / kOutputSummaryName,
                      summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

void ListRunOutputs(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / kOutputSummaryName;
  if (!std::filesystem::exists(path)) return;
  nlohmann::json summary;
  std::ifstream(path) >> summary;
  nlohmann::json& outputs = summary["outputs"];
  if (!outputs.is_object()) outputs = nlohmann::json::object();
  const std::vector<std::string> files = FilesUnder(dir);
  outputs["files"] = files;
  if (!outputs.contains("figures")) {
    nlohmann::json figures = nlohmann::json::array();
    for (const std::string& file : files) {
      const std::filesystem::path png(file);
      if (png.extension() != ".png") continue;
      nlohmann::json figure = {{"png", file}};
      const std::string svg = std::filesystem::path(png).replace_extension(".svg").generic_string();
      if (std::binary_search(files.begin(), files.end(), svg)) figure["svg"] = svg;
      figures.push_back(figure);
    }
    outputs["figures"] = figures;
  }
  WriteFileAtomically(path, summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
                                "\n");
}

}  // namespace lookahead
