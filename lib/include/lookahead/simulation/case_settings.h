#pragma once
/// @file
/// The settings schema: every setting of a closed-loop case described once, as data, for
/// every front-end. An entry gives the setting's case-file key, flag, Python keyword and sweep
/// key, its type, range and unit, its default and where the default comes from, what it
/// applies to, the conditions under which a case reads it and the settings it excludes, its
/// one-line help, and the one function that applies a value to a ClosedLoopCase.
///
/// The front-ends derive from the table: the study flags and their --help text, the case
/// file's key lists, types, ranges and "unknown key" messages, the overrides and the rule
/// "a setting the case would not read is refused" (RequireSettingsRead), the sweep's grid
/// keys, the Python keywords and their docstrings, and the README's key table
/// (CaseSettingsMarkdownTable). A bad value gives the same text from every front-end
/// (CheckSettingValue); each front-end only puts where it came from before it.

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lookahead {

struct ClosedLoopCase;

/// The largest lookahead step count: a million steps per lookahead (a run makes thousands of
/// lookaheads; RK4's error at h = 1e-6 T is far below round-off already).
inline constexpr int kMaxLookaheadSteps = 1000000;

/// The type of a setting's value.
enum class SettingType {
  kReal,     ///< a finite number
  kInteger,  ///< an integer
  kBoolean,  ///< true or false
  kName,     ///< one of the entry's choices
  kText,     ///< text parsed by the entry's apply function (--input-limits "U" or "LO:HI")
  kVector,   ///< an array of finite numbers (its size: CaseSetting::size)
  kTable,    ///< a table of numbers with the keys CaseSetting::fields (alpha_schedule)
};

/// "real", "integer", "boolean", "name", "text", "array", "table".
std::string SettingTypeName(SettingType type);

/// The size of a kVector setting.
enum class SettingSize {
  kAny,              ///< not a vector
  kStateDimension,   ///< n, the plant's states
  kInputDimension,   ///< k, the plant's inputs (a single number stands for all when
                     ///< CaseSetting::number_fills_vector)
  kTwo,              ///< a window [a, b]
};

/// The part of a run a setting belongs to, so that a front-end that runs only some parts refuses
/// the others by data (a memoryless plant has no lookahead, an NMPC case no Newton-flow
/// controller, most studies no controller variants: RequireSettingGroups).
enum class SettingGroup {
  kRun,                ///< the run itself: its times, initial values and windows
  kLoop,               ///< the closed loop's integrator, step and tolerances
  kLookahead,          ///< the lookahead simulation's integrator and steps
  kPrediction,         ///< the Newton-flow prediction: T, preview, derivative method
  kGain,               ///< the controller gain alpha (or its schedule)
  kControllerVariant,  ///< the flow law, the Newton step and the input box
  kSampledData,        ///< the sample period, the measurement noise, the input delay
};

/// "the controller variants (law, Newton step, input box)": a group as named in messages.
std::string SettingGroupText(SettingGroup group);

/// A value of a setting, as given and parsed by its type.
struct SettingValue {
  std::string text;             ///< as given: "1e-6", "damped", "[0, 2]", "true"
  double number = 0.0;          ///< kReal, kInteger (exact up to 2^53), kBoolean (0 or 1)
  std::vector<double> numbers;  ///< kVector (and a kInputDimension number: one entry), kTable

  /// A value of a number, formatted so that it round-trips.
  static SettingValue Number(double value);
  /// A name or text.
  static SettingValue Text(std::string text);
  /// An array.
  static SettingValue Numbers(std::vector<double> values);
  /// A boolean.
  static SettingValue Boolean(bool value);
};

/// A condition under which a case reads a setting, e.g. the Newton step is damped.
struct SettingCondition {
  /// What must hold, for messages: "controller.newton = \"damped\"".
  std::string text;
  /// The settings whose values decide it ("newton"): their origin is named when it fails.
  std::vector<std::string> decided_by;
  /// Whether it holds for a case (after every given setting was applied).
  bool (*holds)(const ClosedLoopCase&);
  /// What the case has instead, for messages: "\"lu\"".
  std::string (*actual)(const ClosedLoopCase&);
};

/// One setting of a closed-loop case. Empty front-end columns mean that front-end does not
/// offer the setting.
struct CaseSetting {
  std::string name;       ///< the one name: the overrides' JSON key and the settings' id
  std::string file_key;   ///< the case file's dotted key ("controller.alpha"); "" none
  std::string flag;       ///< the study flag ("--alpha"); "" none
  std::string python;     ///< the keyword of lookahead.run_case ("alpha"); "" none
  std::string sweep_key;  ///< the grid field of sweep ("controller.alpha"); "" none
  SettingType type = SettingType::kReal;  ///< the value's type
  /// Range of numbers (kReal, kInteger, every entry of kVector and kTable): the lower bound.
  double minimum = -1e308;
  double maximum = 1e308;  ///< the upper bound
  bool minimum_excluded = false;  ///< true: value > minimum
  bool maximum_excluded = false;  ///< true: value < maximum
  const std::vector<std::string>& (*choices)() = nullptr;  ///< kName: the valid names
  SettingSize size = SettingSize::kAny;              ///< kVector
  bool number_fills_vector = false;                  ///< kVector: a number stands for all
  std::vector<std::string> fields;                   ///< kTable: its keys, in order
  std::string unit;            ///< "s", "1/s", "" (dimensionless)
  std::string default_value;   ///< "1", "euler", "required" (no default)
  std::string default_source;  ///< "the paper (Section III)", "the library"
  std::string applies_to;      ///< "Newton-flow cases", "sampled-data cases", ...
  SettingGroup group = SettingGroup::kRun;  ///< the part of a run it belongs to
  std::vector<SettingCondition> read_when;  ///< all must hold for a case to read the value
  std::vector<std::string> excludes;        ///< settings that may not be given with it
  /// Settings of a lower layer that a value of this one replaces: an integrator name over a
  /// case file replaces the file's settings of the old scheme (its steps or tolerances),
  /// which are then neither applied nor refused when the new scheme does not read them.
  std::vector<std::string> replaces;
  std::string help;                         ///< one line
  /// Applies a checked value to the case (the plant is set: vector sizes are known).
  void (*apply)(ClosedLoopCase&, const SettingValue&) = nullptr;
};

/// Every setting, in the order they are applied (integrator names before their steps and
/// tolerances, so that a name drops the settings it does not read before they are given).
const std::vector<CaseSetting>& CaseSettings();

/// The entry of `name`; nullptr when none.
const CaseSetting* FindCaseSetting(const std::string& name);
/// The entry whose flag is `flag` ("--alpha"); nullptr when none.
const CaseSetting* FindCaseSettingByFlag(const std::string& flag);
/// The entry whose case-file key is `file_key` ("controller.alpha"); nullptr when none.
const CaseSetting* FindCaseSettingByFileKey(const std::string& file_key);
/// The entry whose Python keyword is `keyword`; nullptr when none.
const CaseSetting* FindCaseSettingByPython(const std::string& keyword);
/// The entry whose sweep key is `sweep_key`; nullptr when none.
const CaseSetting* FindCaseSettingBySweepKey(const std::string& sweep_key);

/// The keys of the case file's table `section` ("controller", "loop", "lookahead",
/// "simulation", "analysis", "controller.input_limits") that are settings, in schema order.
std::vector<std::string> CaseSettingKeysOfSection(const std::string& section);

/// What a setting is called in messages: its case-file key, else its name.
std::string SettingLabel(const CaseSetting& setting);

/// A bad value of a setting: the same text from every front-end ("controller.alpha = -1:
/// must be > 0"); each front-end puts where the value came from before it.
class InvalidSettingValue : public std::invalid_argument {
 public:
  /// @param setting the entry. @param message the whole text.
  InvalidSettingValue(const CaseSetting& setting, const std::string& message);
  /// The entry's name.
  const std::string& setting() const { return setting_; }

 private:
  std::string setting_;
};

/// Checks a value against the entry's type, choices and range, filling `number` / `numbers`
/// from `text` when they are empty (a value from text: a flag, a grid point). Vector sizes are
/// checked by the case's validation, which knows the plant.
/// @throws InvalidSettingValue "SETTING = TEXT: must be > 0" (or "is not a finite decimal
///   number ...", "must be one of a, b", "must be an integer >= 1").
SettingValue CheckSettingValue(const CaseSetting& setting, SettingValue value);

/// A value given as text (a flag, a sweep grid entry), parsed by the entry's type and checked
/// (CheckSettingValue). Arrays are written "[1, 2]" or "1,2".
SettingValue ParseSettingText(const CaseSetting& setting, const std::string& text);

/// One setting given to a case, and where it came from for messages ("--newton-damping",
/// "case.toml:5:3", "grid point controller.alpha=2", "keyword newton_damping").
struct GivenSetting {
  const CaseSetting* setting = nullptr;  ///< the entry
  SettingValue value;                    ///< the checked value
  std::string origin;                    ///< where it came from; "" the case itself
  /// Which layer gave it: 0 the case file, 1 the overrides over it. Settings of one layer
  /// that exclude each other are refused; a later layer replaces an earlier one's value.
  int layer = 0;
};

/// Applies each given setting by its entry's apply function, in schema order (a later value of
/// the same setting replaces an earlier one). The label is kept.
ClosedLoopCase ApplyGivenSettings(ClosedLoopCase spec, const std::vector<GivenSetting>& given);

/// The rule "a setting the case would not read is refused, never ignored": for each given
/// setting, every condition of its entry's read_when must hold for `spec` (the case after
/// applying all of them), and no two given settings may exclude each other.
/// @throws InvalidSettingValue "ORIGIN: controller.newton_damping = 0.1: not read: it is read
///   when controller.newton = "damped", and this case has "lu" (from --newton)" naming the
///   setting, its value, the condition and what decided it.
void RequireSettingsRead(const ClosedLoopCase& spec, const std::vector<GivenSetting>& given);

/// The same rule for a run of several cases (a study's): a given setting is refused when no
/// case of the run reads it.
/// @throws InvalidSettingValue as above, naming the first case that does not read it.
void RequireSettingsReadByRun(const std::vector<ClosedLoopCase>& run,
                              const std::vector<GivenSetting>& given);

/// Refuses every given setting whose entry's group is not one of `groups`: the front-end runs
/// no part that would read it (a study without controller variants, a memoryless plant).
/// @param given the settings given. @param groups the groups the run takes.
/// @param why what the run lacks, for the message ("a memoryless plant y = g(u) has no
///   lookahead").
/// @throws InvalidSettingValue "ORIGIN: controller.law = \"feedforward\": WHY (the
///   controller variants (law, Newton step, input box)); drop it", naming the entry's group.
void RequireSettingGroups(const std::vector<GivenSetting>& given,
                          const std::vector<SettingGroup>& groups, const std::string& why);

/// The help text of a setting's flag, from its entry: the help, the range (SettingRangeText),
/// the unit and the default with its source: "lookahead horizon T (> 0; unit s; default
/// required, from the case)".
std::string SettingHelpText(const CaseSetting& setting);

/// The README's key table of the settings, as Markdown: one row per entry with its case-file
/// key, flag, Python keyword, sweep key, type and range, unit, default (and its source),
/// what it applies to, when it is read, and its help.
std::string CaseSettingsMarkdownTable();

/// "> 0", ">= 1 and <= 1000000", "in (0, 1)", "one of euler, rk4": the range of an entry.
std::string SettingRangeText(const CaseSetting& setting);

}  // namespace lookahead
