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

#include "lookahead/integrators/integrator_config.h"
#include "lookahead/simulation/closed_loop_case_overrides.h"

// CLI11 costs about 4.7 s of CPU per file that includes it: declared here, included only by the
// files that add or parse flags.
namespace CLI {
class App;
}  // namespace CLI

namespace lookahead {

/// The values of the shared flags. An absent optional means "not given": the study then uses
/// the paper's settings for that quantity. Numbers are already checked (see RunStudy).
struct StudyOptions {
  std::string study;                ///< the study's name
  /// The directory to write into: a hidden staging directory beside --out while the run lasts
  /// (RunStudy puts it in --out's place when the body returns, or removes it).
  std::filesystem::path out;
  std::filesystem::path out_requested;  ///< --out as given, default results/<study>
  std::optional<std::string> loop_integrator;       ///< --loop-integrator, an IntegratorNames()
  std::optional<std::string> lookahead_integrator;  ///< --lookahead-integrator, likewise
  std::optional<double> dt;               ///< --dt, the loop's time step, > 0
  std::optional<int> lookahead_steps;     ///< --lookahead-steps, fixed steps per lookahead, >= 1
  std::optional<double> rtol;             ///< --rtol of adaptive integrators, > 0
  std::optional<double> atol;             ///< --atol of adaptive integrators, > 0
  std::optional<std::string> sensitivity; ///< --sensitivity, one of DerivativeMethodNames()
  std::optional<std::string> preview;     ///< --preview, one of ReferencePreviewNames()
  std::optional<double> T;                ///< --T, the lookahead horizon, > 0
  std::optional<double> alpha;            ///< --alpha, the controller gain, > 0
  std::optional<std::string> law;         ///< --law, one of ControlLawNames()
  std::optional<std::string> newton;      ///< --newton, one of NewtonStepMethodNames()
  std::optional<double> newton_damping;   ///< --newton-damping lambda > 0 (--newton damped)
  std::optional<double> newton_cutoff;    ///< --newton-cutoff in (0, 1) (--newton pinv)
  /// --input-limits: a box kept by the barrier, as text "U" (|u_i| <= U), "LO:HI", or one
  /// such entry per input separated by commas (see ParseInputLimitsText).
  std::optional<std::string> input_limits;
  std::optional<double> barrier_gamma;    ///< --barrier-gamma, the barrier's gamma > 0
  bool quick = false;                     ///< --quick: a reduced case set for smoke tests
  std::optional<std::uint64_t> seed;      ///< --seed for studies that randomise
  std::vector<std::string> command_line;  ///< argv, argv[0] first (for JsonSummary)

  /// `paper` with the lookahead overrides applied: name from --lookahead-integrator (an
  /// adaptive name drops the paper's step setting), step_count from --lookahead-steps (clearing
  /// step_size; kept for an adaptive scheme so that validating the config refuses it), rtol and
  /// atol.
  IntegratorConfig LookaheadIntegratorConfig(IntegratorConfig paper) const;
  /// `paper` with the loop overrides applied: name from --loop-integrator (an adaptive name
  /// drops the paper's step setting), rtol and atol (--dt is the study's to interpret).
  IntegratorConfig LoopIntegratorConfig(IntegratorConfig paper) const;

  /// The shared flags that replace a case's settings, as the library's CaseOverrides.
  CaseOverrides Overrides() const;

  /// Every shared option as a JSON object, null for the ones not given (for summary.json).
  nlohmann::json ToJson() const;
};

/// The kind of number a flag takes, for CheckNumberText.
enum class NumberKind {
  kReal,      ///< a finite double
  kInteger,   ///< a signed integer
  kUnsigned,  ///< an integer >= 0, written without a sign
};

/// The one parser's syntax check of every numeric flag (RunStudy applies it to every option
/// whose type is a number, shared or study-specific, before CLI11 converts the text): a
/// decimal number, optionally signed ("-" only for kUnsigned: none), with fraction and
/// exponent for kReal only. Refused: empty text, leading or trailing spaces or junk,
/// hexadecimal, nan, inf, and values out of the double's range (1e999, 1e-999) or of int64 /
/// uint64. Returns "" when `text` is good, else what is wrong, e.g. "\"0x10\" is not a decimal
/// number" (long text is shortened to 40 characters).
std::string CheckNumberText(const std::string& text, NumberKind kind);

/// Parses the command line with `app` (CLI11), refusing an empty value of every option that
/// takes one, named with what it takes: "--out ''" (CLI11 would take it) and "--name=" (CLI11
/// would take the next argument as the value). Numbers get CheckNumberText's message, the
/// others "<flag>: empty value; expected <the option's help text>". Used by RunStudy and by
/// run_all, so that every program refuses them alike.
/// @throws CLI::ParseError as CLI::App::parse does (CLI::ValidationError for an empty value).
void ParseRefusingEmptyValues(CLI::App& app, int argc, char** argv);

/// The largest --lookahead-steps: a million steps per lookahead (a run makes thousands of
/// lookaheads; RK4's error at h = 1e-6 T is far below round-off already).
inline constexpr int kMaxLookaheadSteps = 1000000;

/// One input's interval of --input-limits.
struct InputInterval {
  double lower;
  double upper;
};
/// Parses --input-limits text: comma-separated entries, each "U" (the interval [-U, U], U > 0)
/// or "LO:HI" (LO < HI), numbers by CheckNumberText's rules. One entry applies to every input,
/// otherwise there is one per input (checked against the plant by the case's validation).
/// @throws std::invalid_argument naming --input-limits and the bad entry.
std::vector<InputInterval> ParseInputLimitsText(const std::string& text);

/// True when a flag of the controller variants is given (--law, --newton, --newton-damping,
/// --newton-cutoff, --input-limits, --barrier-gamma).
bool HasControllerFlags(const StudyOptions& options);
/// "--law feedforward --newton damped": the controller variants' flags given, with values.
std::string GivenControllerFlags(const StudyOptions& options);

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
  /// True for a study whose closed-loop cases take the controller variants' flags (--law,
  /// --newton, --newton-damping, --newton-cutoff, --input-limits, --barrier-gamma) through
  /// ApplyStudyOptions; any other study refuses them (exit 2).
  bool takes_controller_flags = false;
  /// False for a process that computes but writes nothing (an MPI rank other than 0): no
  /// output directory is staged, locked or checked, and options.out is --out as given.
  bool writes_output = true;
  /// True for a program whose case file sets the controller variants (track, compare, ...):
  /// --newton-damping and --newton-cutoff are then checked against the case's Newton step
  /// (the file's controller.newton, or --newton) by the program (CaseProgram::Load), not
  /// refused here for want of --newton.
  bool controller_flags_over_case_file = false;
  /// True for a study that draws random numbers from --seed (integrator_comparison, platoon);
  /// any other study refuses --seed (exit 2), which would change nothing.
  bool takes_seed = false;
};

/// Parses and checks the command line, creates the output directory, runs `body` and maps
/// failures to exit statuses as described in this file's header. Returns the process's exit
/// status (body's return value on success).
/// Checks: dt, rtol, atol, T, alpha finite and > 0; lookahead-steps >= 1; integrator,
/// sensitivity and preview names in their lists (a wrong one is reported with the valid ones).
int RunStudy(int argc, char** argv, const StudyDescription& description,
             const std::function<int(const StudyOptions&)>& body);

}  // namespace lookahead
