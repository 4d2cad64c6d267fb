#include "programs/common/case_program.h"

#include <stdexcept>

#include <CLI/CLI.hpp>

#include "common/closed_loop_case.h"
#include "lookahead/reporting/closed_loop_case_report.h"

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

// The controller variants' flags given, by their StudyOptions::ToJson() keys.
nlohmann::json ControllerFlagsJson(const StudyOptions& options) {
  const nlohmann::json given = options.ToJson();
  nlohmann::json json = nlohmann::json::object();
  for (const char* key :
       {"law", "newton", "newton_damping", "newton_cutoff", "input_limits", "barrier_gamma"}) {
    if (!given.at(key).is_null()) json[key] = given.at(key);
  }
  return json;
}

// "FILE:LINE:COLUMN" of a key of the file.
std::string Where(const CaseFile& file, const std::string& key) {
  const SourcePosition at = file.PositionOf(key);
  return file.source + ":" + std::to_string(at.line) + ":" + std::to_string(at.column);
}

// Where the file's Newton step comes from: its key, or the default.
std::string FileNewton(const CaseFile& file) {
  if (file.positions.count("controller.newton")) {
    return "controller.newton at " + Where(file, "controller.newton");
  }
  return "the default of " + file.source + ", which sets no controller.newton";
}

// The Newton flags against the file's Newton step (before the flags are applied): a damping or
// a cut-off must meet the method that reads it, whichever of file and flags gives each.
void RequireNewtonFlagsFit(const CaseFile& file, const StudyOptions& options) {
  const NewtonStepConfig& newton = file.closed_loop.newton;
  const std::string method =
      options.newton.value_or(NewtonStepMethodName(newton.method));
  struct Setting {
    const char* flag;
    const char* key;
    const char* method;
    bool in_file;
    bool in_flags;
  };
  for (const Setting& s :
       {Setting{"--newton-damping", "controller.newton_damping", "damped",
                newton.damping.has_value(), options.newton_damping.has_value()},
        Setting{"--newton-cutoff", "controller.newton_cutoff", "pinv",
                newton.singular_value_cutoff.has_value(), options.newton_cutoff.has_value()}}) {
    if (method == s.method) continue;
    if (s.in_flags) {
      throw std::invalid_argument(
          "Invalid command line: " + GivenControllerFlags(options) + ": " + s.flag +
          " is read with the Newton step \"" + s.method + "\" only, and this case's is \"" +
          method + "\" (" + (options.newton ? std::string("--newton") : FileNewton(file)) +
          "); give --newton " + s.method);
    }
    if (s.in_file) {
      throw std::invalid_argument("Invalid command line: --newton " + method + ": the case file "
                                  "sets " + s.key + " (" + Where(file, s.key) + "), which only "
                                  "the Newton step \"" + s.method + "\" reads; drop it from "
                                  "the file or give --newton " + s.method);
    }
  }
}

// An NMPC case takes the loop's and the lookahead's flags (the lookahead integrator advances
// its shooting intervals); the Newton-flow controller's flags have nothing to set.
void RefuseNewtonFlowFlags(const StudyOptions& options) {
  const nlohmann::json given = options.ToJson();
  for (const char* key : {"T", "alpha", "preview", "sensitivity"}) {
    if (given.at(key).is_null()) continue;
    std::string flag = std::string("--") + key;
    for (char& ch : flag) ch = ch == '_' ? '-' : ch;
    throw std::invalid_argument("Invalid command line: " + flag +
                                ": controller.kind = \"nmpc\" has no Newton-flow controller "
                                "(set the NMPC in [nmpc])");
  }
  if (HasControllerFlags(options)) {
    throw std::invalid_argument("Invalid command line: " + GivenControllerFlags(options) +
                                ": controller.kind = \"nmpc\" has no Newton-flow controller "
                                "(its box is [controller.input_limits])");
  }
}

}  // namespace

CaseProgram::CaseProgram(std::vector<UnusedFlag> unused) : unused_(std::move(unused)) {}

void CaseProgram::AddArgument(CLI::App& app) {
  app.add_option("case", path_, "the case file (TOML): plant, reference, controller, "
                                "integrators, simulation, analysis (see data/cases/README.md)")
      ->required();
}

StudyDescription CaseProgram::Description(std::string name, std::string summary,
                                          std::function<void(const StudyOptions&)> validate) {
  StudyDescription description{std::move(name), std::move(summary),
                               [this](CLI::App& app) { AddArgument(app); }, std::move(validate)};
  description.takes_controller_flags = true;
  description.controller_flags_over_case_file = true;
  return description;
}

void CaseProgram::Load(const StudyOptions& options) {
  const nlohmann::json given = options.ToJson();
  for (const UnusedFlag& unused : unused_) {
    std::string key = unused.flag.substr(2);
    for (char& ch : key) ch = ch == '-' ? '_' : ch;
    const bool set = key == "quick" ? options.quick : !given.at(key).is_null();
    if (set) throw std::invalid_argument("Invalid command line: " + unused.flag + ": " + unused.why);
  }
  CaseFile file = LoadCaseFile(path_);
  if (file.is_nmpc()) {
    if (!accepts_nmpc_) {
      file.Fail("controller.kind", "\"nmpc\": this program analyses the Newton-flow loop; "
                                   "track runs the NMPC");
    }
    RefuseNewtonFlowFlags(options);
    file = ApplyCaseOverrides(std::move(file), options.Overrides());
    ValidateNmpcCase(file);
    file_ = std::move(file);
    return;
  }
  const std::string file_label = file.closed_loop.label;
  file = ApplyCaseOverrides(std::move(file), options.Overrides());
  if (file.memoryless_plant) {
    RefuseLookaheadFlags(options);
    if (HasControllerFlags(options)) {
      throw std::invalid_argument("Invalid command line: " + GivenControllerFlags(options) +
                                  ": a memoryless plant y = g(u) runs the paper's flow only");
    }
    CaseMemorylessFlowSettings(file);
  } else {
    RequireNewtonFlagsFit(file, options);
    file.closed_loop = ApplyControllerOptions(std::move(file.closed_loop), options);
    // One mark with every override, the shared flags' and the controller flags' (the label
    // ApplyCaseOverrides marked with the shared flags alone is replaced).
    nlohmann::json given = CaseOverridesToJson(options.Overrides());
    given.update(ControllerFlagsJson(options));
    file.closed_loop.label = MarkOverriddenLabel(file_label, given);
    ValidateStudyCases({file.closed_loop}, options);
  }
  file_ = std::move(file);
}

void CaseProgram::Describe(JsonSummary& summary, const StudyOptions& options) const {
  summary.root()["case_file"] = CaseFileToJson(*file_);
  nlohmann::json overrides = CaseOverridesToJson(options.Overrides());
  overrides.update(ControllerFlagsJson(options));
  summary.root()["overrides"] = overrides;
  summary.root()["options"] = options.ToJson();
}

}  // namespace lookahead
