#pragma once
/// @file
/// The command line shared by every study executable (the contract every study keeps)
/// and RunStudy, which turns flags and exceptions into the contract's exit statuses:
///   0  success (or --help),
///   2  usage error: unknown flag, missing or malformed value, bad number or name, an output
///      directory that cannot be written or that another run is writing, or
///      std::invalid_argument from the study; nothing is written,
///   1  any other failure (solver error, I/O error, ...),
///   130 / 143  interrupted by SIGINT / SIGTERM: the run's staged outputs are removed,
/// The outputs of a run appear together or not at all: the body writes into a staging
/// directory (StagedDirectory) that replaces --out whole when the body returns, after RunStudy
/// completed summary.json's "outputs" with every file written; an exception or a signal
/// leaves --out as it was.
/// each failure reported as one line "<study>: <message>" on stderr.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lookahead/core/number_text.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/simulation/input_limits_text.h"
#include "lookahead/simulation/closed_loop_case_overrides.h"

// CLI11 costs about 4.7 s of CPU per file that includes it: declared here, included only by the
// files that add or parse flags.
namespace CLI {
class App;
}  // namespace CLI

namespace lookahead {

/// The values of the shared flags. The settings flags (--T, --alpha, --loop-integrator, ...,
/// one per entry of the settings schema with a flag) are collected as `settings`, each value
/// checked by the schema (ParseSettingText) with its flag as origin; a setting not given keeps
/// the paper's value for that quantity.
struct StudyOptions {
  std::string study;                ///< the study's name
  /// The directory to write into: a hidden staging directory beside --out while the run lasts
  /// (RunStudy puts it in --out's place when the body returns, or removes it).
  std::filesystem::path out;
  std::filesystem::path out_requested;  ///< --out as given, default results/<study>
  CaseOverrides settings;                 ///< the settings flags given, in command-line order
  bool quick = false;                     ///< --quick: a reduced case set for smoke tests
  std::optional<std::uint64_t> seed;      ///< --seed for studies that randomise
  std::vector<std::string> command_line;  ///< argv, argv[0] first (for JsonSummary)

  /// The number given for the setting `name` (an entry of CaseSettings()); nullopt when not
  /// given.
  std::optional<double> Number(const std::string& name) const;
  /// The name or text given for the setting `name`; nullopt when not given.
  std::optional<std::string> Text(const std::string& name) const;
  /// True when the setting `name` is given.
  bool Has(const std::string& name) const { return settings.Has(name); }

  /// `paper` with the lookahead overrides applied: name from --lookahead-integrator (an
  /// adaptive name drops the paper's step setting), step_count from --lookahead-steps (clearing
  /// step_size; kept for an adaptive scheme so that validating the config refuses it), rtol and
  /// atol.
  IntegratorConfig LookaheadIntegratorConfig(IntegratorConfig paper) const;
  /// `paper` with the loop overrides applied: name from --loop-integrator (an adaptive name
  /// drops the paper's step setting), rtol and atol (--dt is the study's to interpret).
  IntegratorConfig LoopIntegratorConfig(IntegratorConfig paper) const;

  /// Every shared option as a JSON object (for summary.json): "out", one member per settings
  /// flag by its name without dashes ("sensitivity", "newton_damping"), null when not given,
  /// "quick" and "seed".
  nlohmann::json ToJson() const;
};

/// "--law feedforward --newton damped": the settings flags given, with their values as given.
std::string GivenSettingsFlags(const CaseOverrides& settings);

/// Parses the command line with `app` (CLI11), refusing an empty value of every option that
/// takes one, named with what it takes: "--out ''" (CLI11 would take it) and "--name=" (CLI11
/// would take the next argument as the value). Numbers get CheckNumberText's message, the
/// others "<flag>: empty value; expected <the option's help text>". Used by RunStudy and by
/// run_all, so that every program refuses them alike.
/// @throws CLI::ParseError as CLI::App::parse does (CLI::ValidationError for an empty value).
void ParseRefusingEmptyValues(CLI::App& app, int argc, char** argv);



/// A flag a study does not read, refused (exit 2) with why when given: a settings flag
/// ("--preview") or --quick.
struct RefusedFlag {
  std::string flag;  ///< e.g. "--preview"
  std::string why;   ///< e.g. "the target of an equilibrium is constant"
};

/// The setting groups a study takes by default: the loop, the lookahead, the prediction and the
/// gain (not the controller variants).
std::vector<SettingGroup> StudySettingGroups();
/// StudySettingGroups() and the controller variants.
std::vector<SettingGroup> StudySettingGroupsWithControllerVariants();

/// What RunStudy needs to know about a study.
struct StudyDescription {
  std::string name;     ///< executable name, used in messages and the default --out
  std::string summary;  ///< first lines of --help: the question, what it writes
  /// Optional: adds study-specific flags to the parser (bind them to the study's variables;
  /// CLI11 checks such as ->check(CLI::PositiveNumber) become usage errors, exit 2).
  std::function<void(CLI::App&)> add_flags;
  /// Optional: checks study-specific values after parsing, before anything is written;
  /// std::invalid_argument from it is a usage error (exit 2).
  std::function<void(const StudyOptions&)> validate;
  /// The setting groups of the schema whose flags the study takes (RequireSettingGroups);
  /// a settings flag of another group is refused (exit 2).
  std::vector<SettingGroup> setting_groups = StudySettingGroups();
  /// Why a settings flag of another group is refused; "" says "<name> runs no case that
  /// reads it".
  std::string settings_refused_why{};
  /// False for a process that computes but writes nothing (an MPI rank other than 0): no
  /// output directory is staged, locked or checked, and options.out is --out as given.
  bool writes_output = true;
  /// Flags the study refuses with a reason of its own (checked before `validate`).
  std::vector<RefusedFlag> refused{};
  /// True for a study that draws random numbers from --seed (integrator_comparison, platoon);
  /// any other study refuses --seed (exit 2), which would change nothing.
  bool takes_seed = false;
};

/// Parses and checks the command line, creates the output directory, runs `body` and maps
/// failures to exit statuses as described in this file's header. Returns the process's exit
/// status (body's return value on success).
/// Checks: every settings flag's value by the schema (CheckSettingValue's message after
/// "Invalid command line: --alpha: "), the setting groups the study takes, its refused flags
/// and --seed, then the study's validate.
int RunStudy(int argc, char** argv, const StudyDescription& description,
             const std::function<int(const StudyOptions&)>& body);

}  // namespace lookahead
