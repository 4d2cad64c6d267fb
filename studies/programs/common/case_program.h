#pragma once
/// @file
/// What the case-file programs (track, boundary, compare) share: the one positional argument
/// CASE.toml, loading it with the shared flags applied over the file's settings (each override
/// recorded in summary.json), and the usage checks before anything is written.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/study_options.h"
#include "lookahead/cases/case_file.h"
#include "lookahead/io/json_summary.h"

namespace lookahead {

/// The case file of one program run.
class CaseProgram {
 public:
  /// @param refused the shared flags this program refuses, with why (StudyDescription::refused).
  explicit CaseProgram(std::vector<RefusedFlag> refused);

  /// Adds the required positional argument CASE.toml to the parser.
  void AddArgument(CLI::App& app);

  /// A program's description for RunStudy: `name`, `summary`, the argument CASE.toml, the
  /// refused flags, and `validate` (which calls Load); every setting group is taken (the case
  /// file decides which of them its case reads: Load checks).
  StudyDescription Description(std::string name, std::string summary,
                               std::function<void(const StudyOptions&)> validate);

  /// Loads the file, applies the settings flags over the file's settings (ApplyCaseOverrides)
  /// and checks the result: the schema's rule over both layers (RequireSettingsRead), then
  /// ValidateCasesForFlags as the studies do. The file's keys (layer 0, FILE:LINE:COLUMN) and the
  /// flags (layer 1) must each be read by the case: --newton lu over a file's
  /// controller.newton_damping is refused, as is a --newton-damping that the case's Newton step
  /// does not read. A memoryless case takes only the loop's and the gain's settings, an NMPC
  /// case only the loop's and the lookahead's (RequireSettingGroups). Keeps the result for
  /// file().
  /// @throws CaseFileError or std::invalid_argument (usage errors, exit status 2).
  void Load(const StudyOptions& options);

  /// Lets Load take a case of controller.kind = "nmpc" (track runs it); other programs refuse
  /// one (exit 2), as they analyse the Newton-flow loop.
  void AcceptNmpcCases() { accepts_nmpc_ = true; }

  /// The loaded case (after Load).
  const CaseFile& file() const { return *file_; }

  /// Adds "case_file" (CaseFileToJson: path, text, the controller variants that ran),
  /// "overrides" (CaseOverridesToJson: the flags that replaced a setting of the file, by the
  /// schema's names, e.g. {"T": 0.5, "derivative_method": "analytic"}) and "options" to the
  /// summary's root.
  void Describe(JsonSummary& summary, const StudyOptions& options) const;

 private:
  std::vector<RefusedFlag> refused_;
  std::string path_;
  std::optional<CaseFile> file_;
  bool accepts_nmpc_ = false;
};

}  // namespace lookahead
