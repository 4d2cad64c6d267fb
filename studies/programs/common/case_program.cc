#include "programs/common/case_program.h"

#include <stdexcept>

#include <CLI/CLI.hpp>

#include "common/closed_loop_case.h"
#include "lookahead/reporting/closed_loop_case_report.h"

namespace lookahead {
namespace {

const char* const kMemoryless = "a memoryless plant y = g(u) runs the paper's flow only, with no "
                                "lookahead";
const char* const kNmpc = "controller.kind = \"nmpc\" has no Newton-flow controller (set the NMPC "
                          "in [nmpc]; its box is [controller.input_limits])";

// The flags over the file's settings (ApplyCaseOverrides(CaseFile, ...): the file's keys are
// layer 0, the flags layer 1), a refusal of the schema's rule as a usage error.
CaseFile ApplyFlags(CaseFile file, const StudyOptions& options) {
  try {
    return ApplyCaseOverrides(std::move(file), options.settings);
  } catch (const InvalidSettingValue& error) {
    throw std::invalid_argument(std::string("Invalid command line: ") + error.what());
  }
}

// The schema's refusals as usage errors.
void RequireGroups(const StudyOptions& options, std::vector<SettingGroup> groups, const char* why) {
  try {
    RequireSettingGroups(options.settings.given(), groups, why);
  } catch (const InvalidSettingValue& error) {
    throw std::invalid_argument(std::string("Invalid command line: ") + error.what());
  }
}

}  // namespace

CaseProgram::CaseProgram(std::vector<RefusedFlag> refused) : refused_(std::move(refused)) {}

void CaseProgram::AddArgument(CLI::App& app) {
  app.add_option("case", path_, "the case file (TOML): plant, reference, controller, "
                                "integrators, simulation, analysis (see data/cases/README.md)")
      ->required();
}

StudyDescription CaseProgram::Description(std::string name, std::string summary,
                                          std::function<void(const StudyOptions&)> validate) {
  StudyDescription description{std::move(name), std::move(summary),
                               [this](CLI::App& app) { AddArgument(app); }, std::move(validate)};
  description.setting_groups = StudySettingGroupsWithControllerVariants();
  description.refused = refused_;
  return description;
}

void CaseProgram::Load(const StudyOptions& options) {
  CaseFile file = LoadCaseFile(path_);
  if (file.is_nmpc()) {
    if (!accepts_nmpc_) {
      file.Fail("controller.kind", "\"nmpc\": this program analyses the Newton-flow loop; "
                                   "track runs the NMPC");
    }
    RequireGroups(options, {SettingGroup::kLoop, SettingGroup::kLookahead}, kNmpc);
    file = ApplyFlags(std::move(file), options);
    ValidateNmpcCase(file);
    file_ = std::move(file);
    return;
  }
  if (file.memoryless_plant) {
    RequireGroups(options, {SettingGroup::kLoop, SettingGroup::kGain}, kMemoryless);
    file = ApplyFlags(std::move(file), options);
    CaseMemorylessFlowSettings(file);
    file_ = std::move(file);
    return;
  }
  file = ApplyFlags(std::move(file), options);
  ValidateCasesForFlags({file.closed_loop}, options);
  file_ = std::move(file);
}

void CaseProgram::Describe(JsonSummary& summary, const StudyOptions& options) const {
  summary.root()["case_file"] = CaseFileToJson(*file_);
  summary.root()["overrides"] = CaseOverridesToJson(options.settings);
  summary.root()["options"] = options.ToJson();
}

}  // namespace lookahead
