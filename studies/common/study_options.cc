#include "common/study_options.h"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "lookahead/io/output_listing.h"
#include "lookahead/io/staged_directory.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {
namespace {

const std::string kInvalid = "Invalid command line: ";

// The flags given for the settings, as text, until the schema parses them after CLI11.
using SettingTexts = std::vector<std::pair<const CaseSetting*, std::string>>;

// Messages are reported on one line.
std::string OneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string EndWithNewline(std::string text) {
  if (text.empty() || text.back() != '\n') text += '\n';
  return text;
}

std::optional<NumberKind> KindOfOption(const CLI::Option& option) {
  const std::string type = option.get_type_name();
  if (type.rfind("FLOAT", 0) == 0) return NumberKind::kReal;
  if (type.rfind("UINT", 0) == 0) return NumberKind::kUnsigned;
  if (type.rfind("INT", 0) == 0) return NumberKind::kInteger;
  return std::nullopt;
}

// Every numeric option, shared or the study's own, goes through CheckNumberText.
void CheckEveryNumericOption(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    const std::optional<NumberKind> kind = KindOfOption(*option);
    if (!kind) continue;
    option->check(CLI::Validator(
        [kind](std::string& text) { return CheckNumberText(text, *kind); }, ""));
  }
}

// What is wrong with an empty value of `option`: numbers by CheckNumberText, else the option's
// help text says what it takes.
std::string EmptyValueProblem(const CLI::Option& option) {
  if (const std::optional<NumberKind> kind = KindOfOption(option)) return CheckNumberText("", *kind);
  if (const CaseSetting* setting = FindCaseSettingByFlag(option.get_name())) {
    try {
      ParseSettingText(*setting, "");
    } catch (const InvalidSettingValue& error) {
      return error.what();
    }
  }
  return "empty value; expected " + option.get_description();
}

bool TakesValue(const CLI::Option& option) { return option.get_items_expected_max() > 0; }

// "" as the value of any option that takes one (numbers have CheckNumberText already, the
// settings flags the schema's check after parsing).
void CheckEveryValueIsNotEmpty(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (!TakesValue(*option) || KindOfOption(*option)) continue;
    if (FindCaseSettingByFlag(option->get_name()) != nullptr) continue;
    const std::string problem = EmptyValueProblem(*option);
    option->check(CLI::Validator(
        [problem](std::string& text) { return text.empty() ? problem : std::string(); }, ""));
  }
}

// "--name=" with nothing after "=": CLI11 takes it as "--name" without its value and then takes
// the next argument as the value ("--loop-integrator= --out D" ends in "argument not expected:
// D"), so it is refused here, naming the option.
void RefuseEmptyValuesAfterEquals(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") return;
    if (arg.size() < 4 || arg.rfind("--", 0) != 0 || arg.back() != '=') continue;
    const CLI::Option* option = app.get_option_no_throw(arg.substr(0, arg.size() - 1));
    if (option != nullptr && TakesValue(*option)) {
      throw CLI::ValidationError(option->get_name(), EmptyValueProblem(*option));
    }
  }
}

template <typename T>
void Bind(CLI::App& app, const char* flag, std::optional<T>& target, const std::string& help) {
  // CLI11 2.1 fills std::optional only with CLI11_STD_OPTIONAL; a callback works everywhere.
  app.add_option_function<T>(flag, [&target](const T& value) { target = value; }, help);
}

// One option per entry of the schema with a flag, its help the entry's; the text is kept for
// the schema to parse after CLI11 (CollectSettings).
void AddSettingFlags(CLI::App& app, SettingTexts& texts) {
  for (const CaseSetting& setting : CaseSettings()) {
    if (setting.flag.empty()) continue;
    std::string help = SettingHelpText(setting);
    // CLI11 takes "-1:2" after a flag for an option: a value that may be negative goes after "=".
    const bool may_be_negative = setting.type == SettingType::kText ||
                                 ((setting.type == SettingType::kReal ||
                                   setting.type == SettingType::kInteger) &&
                                  setting.minimum < 0.0);
    if (may_be_negative) help += "; write " + setting.flag + "=-1... for a negative value";
    // Not CLI11's number type names (KindOfOption): the schema checks these values.
    const char* type = setting.type == SettingType::kReal      ? "REAL"
                       : setting.type == SettingType::kInteger ? "N"
                       : setting.type == SettingType::kName    ? "NAME"
                                                               : "TEXT";
    app.add_option_function<std::string>(
           setting.flag,
           [&texts, &setting](const std::string& text) { texts.emplace_back(&setting, text); },
           help)
        ->type_name(type);
  }
}

// Each flag's text parsed and checked by its entry, the flag as origin.
CaseOverrides CollectSettings(const SettingTexts& texts) {
  CaseOverrides settings;
  for (const auto& [setting, text] : texts) {
    try {
      SettingValue value = ParseSettingText(*setting, text);
      // A real as the library formats it, as every message and the label's mark show it (an
      // integer keeps its digits: FormatNumber would write 1000000 as 1e+06).
      if (setting->type == SettingType::kReal) value = SettingValue::Number(value.number);
      settings.Set(setting->name, std::move(value), setting->flag);
    } catch (const InvalidSettingValue& error) {
      throw std::invalid_argument(kInvalid + setting->flag + ": " + error.what());
    }
  }
  return settings;
}

// The flag's JSON key: its name without dashes ("newton_damping").
std::string FlagKey(const std::string& flag) {
  std::string key = flag.substr(2);
  std::replace(key.begin(), key.end(), '-', '_');
  return key;
}

}  // namespace

void ParseRefusingEmptyValues(CLI::App& app, int argc, char** argv) {
  CheckEveryValueIsNotEmpty(app);
  RefuseEmptyValuesAfterEquals(app, argc, argv);
  app.parse(argc, argv);
}

std::string GivenSettingsFlags(const CaseOverrides& settings) {
  std::string text;
  for (const GivenSetting& g : settings.given()) {
    text += (text.empty() ? "" : " ") + g.setting->flag + " " + g.value.text;
  }
  return text;
}

std::vector<SettingGroup> StudySettingGroups() {
  return {SettingGroup::kLoop, SettingGroup::kLookahead, SettingGroup::kPrediction,
          SettingGroup::kGain};
}

std::vector<SettingGroup> StudySettingGroupsWithControllerVariants() {
  std::vector<SettingGroup> groups = StudySettingGroups();
  groups.push_back(SettingGroup::kControllerVariant);
  return groups;
}

std::optional<double> StudyOptions::Number(const std::string& name) const {
  const SettingValue* value = settings.Find(name);
  return value ? std::optional<double>(value->number) : std::nullopt;
}

std::optional<std::string> StudyOptions::Text(const std::string& name) const {
  const SettingValue* value = settings.Find(name);
  return value ? std::optional<std::string>(value->text) : std::nullopt;
}

IntegratorConfig StudyOptions::LookaheadIntegratorConfig(IntegratorConfig paper) const {
  ClosedLoopCase c;
  c.predictor.lookahead = std::move(paper);
  return ApplyCaseOverrides(std::move(c), settings).predictor.lookahead;
}

IntegratorConfig StudyOptions::LoopIntegratorConfig(IntegratorConfig paper) const {
  ClosedLoopCase c;
  c.simulation.loop = std::move(paper);
  return ApplyCaseOverrides(std::move(c), settings).simulation.loop;
}

nlohmann::json StudyOptions::ToJson() const {
  nlohmann::json json = {{"out", out_requested.string()}};
  for (const CaseSetting& setting : CaseSettings()) {
    if (setting.flag.empty()) continue;
    const SettingValue* value = settings.Find(setting.name);
    json[FlagKey(setting.flag)] = value ? SettingValueToJson(setting, *value) : nlohmann::json();
  }
  json["quick"] = quick;
  json["seed"] = seed ? nlohmann::json(*seed) : nlohmann::json();
  return json;
}

namespace {

// ---- the steps of RunStudy -----------------------------------------------------------------

void AddSharedFlags(CLI::App& app, StudyOptions& options, std::string& out, SettingTexts& texts) {
  app.add_option("--out", out, "output directory (created if missing; an earlier output of this "
                               "program is replaced whole, so it holds exactly that run's "
                               "outputs; a directory holding other files is refused; a "
                               "symbolic link is followed)")
      ->capture_default_str();
  AddSettingFlags(app, texts);
  app.add_flag("--quick", options.quick, "a reduced set of cases (smoke test)");
  Bind(app, "--seed", options.seed, "seed of the random number generator (0 to 2^64 - 1)");
}

// The flags CheckTakenFlags refuses are listed apart in --help, under a heading of their own
// after the flags the study takes; they are still parsed, so that giving one says why the study
// refuses it rather than "unknown option". (Not hidden: CLI11 2.1 names a hidden option "" in
// its errors.)
void GroupRefusedFlags(CLI::App& app, const StudyDescription& description) {
  const std::string heading = "Refused by " + description.name + " (exit 2 when given)";
  const auto hide = [&app, &heading](const std::string& flag) {
    if (CLI::Option* option = app.get_option_no_throw(flag)) option->group(heading);
  };
  const std::vector<SettingGroup>& groups = description.setting_groups;
  for (const CaseSetting& setting : CaseSettings()) {
    if (setting.flag.empty()) continue;
    if (std::find(groups.begin(), groups.end(), setting.group) == groups.end()) hide(setting.flag);
  }
  for (const RefusedFlag& refused : description.refused) hide(refused.flag);
  if (!description.takes_seed) hide("--seed");
}

// The study's own refusals of flags it does not read, --seed, and the setting groups it takes.
void CheckTakenFlags(const StudyOptions& options, const StudyDescription& description) {
  for (const RefusedFlag& refused : description.refused) {
    const CaseSetting* setting = FindCaseSettingByFlag(refused.flag);
    const bool given = setting ? options.Has(setting->name) : refused.flag == "--quick" && options.quick;
    if (given) throw std::invalid_argument(kInvalid + refused.flag + ": " + refused.why);
  }
  try {
    RequireSettingGroups(options.settings.given(), description.setting_groups,
                         description.settings_refused_why.empty()
                             ? description.name + " runs no case that reads it"
                             : description.settings_refused_why);
  } catch (const InvalidSettingValue& error) {
    throw std::invalid_argument(kInvalid + error.what());
  }
  if (!description.takes_seed && options.seed) {
    throw std::invalid_argument(kInvalid + "--seed " + std::to_string(*options.seed) + ": " +
                                description.name + " draws no random numbers; drop it");
  }
}

// Parses and checks; returns the exit status when the run stops here (help or usage error).
std::optional<int> ParseAndCheck(int argc, char** argv, const StudyDescription& description,
                                 StudyOptions& options) {
  const std::string& name = description.name;
  CLI::App app{description.summary, name};
  std::string out = "results/" + name;
  SettingTexts texts;
  try {
    AddSharedFlags(app, options, out, texts);
    GroupRefusedFlags(app, description);
    if (description.add_flags) description.add_flags(app);
    CheckEveryNumericOption(app);
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  }
  app.footer("Exit status: 0 success, 2 usage error (nothing written), 1 failure, 130 / 143 "
             "interrupted by SIGINT / SIGTERM (nothing written).");
  try {
    ParseRefusingEmptyValues(app, argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << EndWithNewline(app.help());
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << EndWithNewline(app.help("", CLI::AppFormatMode::All));
    return 0;
  } catch (const CLI::ParseError& error) {
    std::cerr << name << ": " << OneLine(error.what()) << " (see --help)\n";
    return 2;
  }
  try {
    options.out = out;
    options.out_requested = out;
    options.settings = CollectSettings(texts);
    CheckTakenFlags(options, description);
    if (description.validate) description.validate(options);
  } catch (const std::invalid_argument& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  }
  return std::nullopt;
}

// The body of a process that writes nothing, with RunStudy's mapping of exceptions.
int RunWithoutOutput(const std::string& name, const StudyOptions& options,
                     const std::function<int(const StudyOptions&)>& body) {
  try {
    return body(options);
  } catch (const std::invalid_argument& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  }
}

}  // namespace

int RunStudy(int argc, char** argv, const StudyDescription& description,
             const std::function<int(const StudyOptions&)>& body) {
  const std::string& name = description.name;
  StudyOptions options;
  options.study = name;
  for (int i = 0; i < argc; ++i) options.command_line.emplace_back(argv[i]);
  if (const std::optional<int> status = ParseAndCheck(argc, argv, description, options)) {
    return *status;
  }
  if (!description.writes_output) return RunWithoutOutput(name, options, body);
  RemoveStagedDirectoriesOnInterrupt(name);
  try {
    std::optional<StagedDirectory> stage;
    try {
      stage.emplace(options.out_requested, name, "--out");
      options.out = stage->path();
    } catch (const std::invalid_argument& error) {
      std::cerr << name << ": " << OneLine(error.what()) << "\n";
      return 2;
    }
    // A body that returns (even with a failure status, e.g. a check that failed but whose
    // summary says so) has written its outputs: they go in place together.
    const int status = body(options);
    ListRunOutputs(stage->path());
    stage->Commit();
    return status;
  } catch (const std::invalid_argument& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  } catch (...) {
    std::cerr << name << ": unknown exception\n";
    return 1;
  }
}

}  // namespace lookahead
