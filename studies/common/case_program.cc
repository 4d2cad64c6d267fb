#include "common/case_program.h"

#include <stdexcept>

#include <CLI/CLI.hpp>

#include "common/closed_loop_case.h"

namespace lookahead {
namespace {

// The flags a memoryless case (no state, no lookahead) cannot take.
void RefuseLookaheadFlags(const StudyOptions& options) {
  const nlohmann::json given = options.ToJson();
  for (const char* key : {"lookahead_integrator", "lookahead_steps", "sensitivity", "preview", "T"}) {
    if (given.at(key).is_null()) continue;
    std::string flag = std::string("--") + key;
    for (char& ch : flag) ch = ch == '_' ? '-' : ch;
    throw std::invalid_argument("Invalid command line: " + flag +
                                ": a memoryless plant y = g(u) has no lookahead");
  }
}

}  // namespace

CaseProgram::CaseProgram(std::vector<UnusedFlag> unused) : unused_(std::move(unused)) {}

void CaseProgram::AddArgument(CLI::App& app) {
  app.add_option("case", path_, "the case file (TOML): plant, reference, controller, "
                                "integrators, simulation, analysis (see README)")
      ->required();
}

void CaseProgram::Load(const StudyOptions& options) {
  const nlohmann::json given = options.ToJson();
  for (const UnusedFlag& unused : unused_) {
    std::string key = unused.flag.substr(2);
    for (char& ch : key) ch = ch == '-' ? '_' : ch;
    const bool set = key == "quick" ? options.quick : !given.at(key).is_null();
    if (set) throw std::invalid_argument("Invalid command line: " + unused.flag + ": " + unused.why);
  }
  CaseFile file = ApplyCaseOverrides(LoadCaseFile(path_), options.Overrides());
  if (file.memoryless_plant) {
    RefuseLookaheadFlags(options);
    CaseMemorylessFlowSettings(file);
  } else {
    ValidateStudyCases({file.closed_loop}, options);
  }
  file_ = std::move(file);
}

void CaseProgram::Describe(JsonSummary& summary, const StudyOptions& options) const {
  summary.root()["case_file"] = CaseFileToJson(*file_);
  summary.root()["overrides"] = options.Overrides().ToJson();
  summary.root()["options"] = options.ToJson();
}

}  // namespace lookahead
