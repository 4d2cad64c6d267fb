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

/// The shared flags a program does not read; each is refused (exit 2) when given, with `why`.
struct UnusedFlag {
  std::string flag;  ///< e.g. "--preview"
  std::string why;   ///< e.g. "the target of an equilibrium is constant"
};

/// The case file of one program run.
class CaseProgram {
 public:
  /// @param unused the shared flags this program refuses.
  explicit CaseProgram(std::vector<UnusedFlag> unused);

  /// Adds the required positional argument CASE.toml to the parser.
  void AddArgument(CLI::App& app);

  /// A program's description for RunStudy: `name`, `summary`, the argument CASE.toml, and
  /// `validate` (which calls Load); the controller variants' flags are taken and checked
  /// against the case file's settings (takes_controller_flags, controller_flags_over_case_file).
  StudyDescription Description(std::string name, std::string summary,
                               std::function<void(const StudyOptions&)> validate);

  /// Loads the file, applies the shared flags (CaseOverrides, then the controller variants'
  /// flags --law, --newton, --newton-damping, --newton-cutoff, --input-limits, --barrier-gamma
  /// over the file's [controller] keys) and checks the result as the studies do
  /// (ValidateStudyCases, naming the flags given). A flag that leaves a key of the file without
  /// meaning is refused (--newton lu over a file's controller.newton_damping), as is a
  /// --newton-damping or --newton-cutoff that the case's Newton step does not read. A
  /// memoryless case accepts only --alpha, --loop-integrator, --dt, --rtol and --atol. Keeps the
  /// result for file().
  /// @throws CaseFileError or std::invalid_argument (usage errors, exit status 2).
  void Load(const StudyOptions& options);

  /// Lets Load take a case of controller.kind = "nmpc" (track runs it); other programs refuse
  /// one (exit 2), as they analyse the Newton-flow loop.
  void AcceptNmpcCases() { accepts_nmpc_ = true; }

  /// The loaded case (after Load).
  const CaseFile& file() const { return *file_; }

  /// Adds "case_file" (CaseFileToJson: path, text, the controller variants that ran),
  /// "overrides" (the flags that replaced a setting of the file, by name, e.g. {"T": 0.5,
  /// "law": "feedforward"}) and "options" to the summary's root.
  void Describe(JsonSummary& summary, const StudyOptions& options) const;

 private:
  std::vector<UnusedFlag> unused_;
  std::string path_;
  std::optional<CaseFile> file_;
  bool accepts_nmpc_ = false;
};

}  // namespace lookahead
