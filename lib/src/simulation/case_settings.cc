#include "lookahead/simulation/case_settings.h"

#include "lookahead/simulation/case_setting_text.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "lookahead/core/number_text.h"
#include "lookahead/core/validation.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {
namespace {

std::string Join(const std::vector<std::string>& names, const char* separator = ", ") {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : separator) + name;
  return joined;
}

const CaseSetting* FindBy(const std::string& value, std::string CaseSetting::*column) {
  if (value.empty()) return nullptr;
  for (const CaseSetting& setting : CaseSettings()) {
    if (setting.*column == value) return &setting;
  }
  return nullptr;
}

bool IsNumeric(SettingType type) {
  return type == SettingType::kReal || type == SettingType::kInteger ||
         type == SettingType::kVector || type == SettingType::kTable;
}

std::string Expected(const CaseSetting& s) { return SettingExpectedText(s); }

// The value as shown in messages: names and text quoted, numbers as given.
std::string ShownValue(const CaseSetting& s, const SettingValue& v) {
  if (s.type == SettingType::kName || s.type == SettingType::kText) return "\"" + v.text + "\"";
  if (!v.text.empty()) return v.text;
  if (v.numbers.empty() && std::isnan(v.number)) return "\"\"";  // empty text of a number
  if (!v.numbers.empty()) {
    std::string list;
    for (double x : v.numbers) list += (list.empty() ? "" : ", ") + FormatNumber(x);
    return "[" + list + "]";
  }
  return FormatNumber(v.number);
}

[[noreturn]] void Refuse(const CaseSetting& s, const SettingValue& v, const std::string& why) {
  throw InvalidSettingValue(s, SettingLabel(s) + " = " + ShownValue(s, v) + ": " + why);
}

bool InRange(const CaseSetting& s, double x) {
  if (!std::isfinite(x)) return false;
  if (s.minimum_excluded ? !(x > s.minimum) : !(x >= s.minimum)) return false;
  if (s.maximum_excluded ? !(x < s.maximum) : !(x <= s.maximum)) return false;
  return s.type != SettingType::kInteger || x == std::floor(x);
}

// "[1, 2]" or "1,2" -> the numbers, each by the one number parser; nullopt on bad text.
std::optional<std::vector<double>> NumbersOfText(std::string text) {
  if (text.size() >= 2 && text.front() == '[' && text.back() == ']') {
    text = text.substr(1, text.size() - 2);
  }
  std::vector<double> numbers;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string entry = text.substr(start, comma == std::string::npos ? std::string::npos
                                                                      : comma - start);
    entry.erase(0, entry.find_first_not_of(' '));
    entry.erase(entry.find_last_not_of(' ') + 1);
    if (!CheckNumberText(entry, NumberKind::kReal).empty()) return std::nullopt;
    numbers.push_back(std::strtod(entry.c_str(), nullptr));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return numbers;
}

bool Lists(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Whether `later` (a higher layer) replaces `earlier`: the same setting, one it excludes, or
// one it replaces (an integrator name the old scheme's settings).
bool Supersedes(const GivenSetting& later, const GivenSetting& earlier) {
  if (later.layer <= earlier.layer) return false;
  if (later.setting == earlier.setting) return true;
  return Lists(later.setting->excludes, earlier.setting->name) ||
         Lists(later.setting->replaces, earlier.setting->name);
}

bool Excludes(const CaseSetting& a, const CaseSetting& b) {
  return std::find(a.excludes.begin(), a.excludes.end(), b.name) != a.excludes.end() ||
         std::find(b.excludes.begin(), b.excludes.end(), a.name) != b.excludes.end();
}

std::string WithOrigin(const GivenSetting& g, const std::string& message) {
  return g.origin.empty() ? message : g.origin + ": " + message;
}

// The given settings still in effect (not replaced by a higher layer).
std::vector<const GivenSetting*> InEffect(const std::vector<GivenSetting>& given) {
  std::vector<const GivenSetting*> kept;
  for (const GivenSetting& g : given) {
    const bool replaced = std::any_of(given.begin(), given.end(), [&g](const GivenSetting& h) {
      return Supersedes(h, g);
    });
    if (!replaced) kept.push_back(&g);
  }
  return kept;
}

// Two settings of one layer that exclude each other.
void RequireNoExclusions(const std::vector<GivenSetting>& given) {
  for (std::size_t i = 0; i < given.size(); ++i) {
    for (std::size_t j = i + 1; j < given.size(); ++j) {
      const GivenSetting& a = given[i];
      const GivenSetting& b = given[j];
      if (a.layer != b.layer || !Excludes(*a.setting, *b.setting)) continue;
      Refuse(*b.setting, b.value,
             "given with " + SettingLabel(*a.setting) + " = " + ShownValue(*a.setting, a.value) +
                 (a.origin.empty() ? "" : " (" + a.origin + ")") + "; give one, not both");
    }
  }
}

// The first condition of g's entry that fails for `spec`; nullptr when all hold.
const SettingCondition* FailedCondition(const GivenSetting& g, const ClosedLoopCase& spec) {
  for (const SettingCondition& condition : g.setting->read_when) {
    if (!condition.holds(spec)) return &condition;
  }
  return nullptr;
}

// Where the settings that decide `condition` were given, e.g. " (from --newton)": those in
// effect (a file's value replaced by a flag's is not named).
std::string DecidedBy(const SettingCondition& condition, const std::vector<GivenSetting>& given) {
  std::vector<std::string> origins;
  for (const GivenSetting* in_effect : InEffect(given)) {
    const GivenSetting& g = *in_effect;
    const auto& by = condition.decided_by;
    if (g.origin.empty() || std::find(by.begin(), by.end(), g.setting->name) == by.end()) continue;
    origins.push_back(g.origin);
  }
  return origins.empty() ? "" : " (from " + Join(origins) + ")";
}

[[noreturn]] void RefuseUnread(const GivenSetting& g, const SettingCondition& condition,
                               const ClosedLoopCase& spec,
                               const std::vector<GivenSetting>& given) {
  const std::string message =
      SettingLabel(*g.setting) + " = " + ShownValue(*g.setting, g.value) +
      ": not read by this case: it is read when " + condition.text + ", and the case has " +
      condition.actual(spec) + DecidedBy(condition, given) + "; drop it or change that";
  throw InvalidSettingValue(*g.setting, WithOrigin(g, message));
}

}  // namespace

// "a number > 0", "an integer >= 1 and <= 100", "true or false", "one of a, b".
std::string SettingExpectedText(const CaseSetting& s) {
  const std::string range = SettingRangeText(s);
  const std::string with_range = range.empty() ? "" : " " + range;
  switch (s.type) {
    case SettingType::kReal: return "a number" + with_range;
    case SettingType::kInteger: return "an integer" + with_range;
    case SettingType::kBoolean: return "true or false";
    case SettingType::kName: return range;
    case SettingType::kText: return "text (" + s.help + ")";
    case SettingType::kVector:
      return std::string(s.number_fills_vector ? "a number or " : "") + "an array of numbers" +
             (range.empty() ? "" : ", each " + range);
    case SettingType::kTable:
      return "a table of numbers {" + Join(s.fields) + "}" + (range.empty() ? "" : ", each " + range);
  }
  return "";
}

InvalidSettingValue SettingRefusal(const CaseSetting& setting, const std::string& shown,
                                   const std::string& why) {
  return InvalidSettingValue(
      setting, SettingLabel(setting) + " = " + shown + ": " +
                   (why.empty() ? "must be " + SettingExpectedText(setting) : why));
}

std::string SettingTypeName(SettingType type) {
  switch (type) {
    case SettingType::kReal: return "real";
    case SettingType::kInteger: return "integer";
    case SettingType::kBoolean: return "boolean";
    case SettingType::kName: return "name";
    case SettingType::kText: return "text";
    case SettingType::kVector: return "array";
    case SettingType::kTable: return "table";
  }
  return "unknown";
}

SettingValue SettingValue::Number(double value) {
  SettingValue v;
  v.text = FormatNumber(value);
  v.number = value;
  return v;
}

SettingValue SettingValue::Text(std::string text) {
  SettingValue v;
  v.text = std::move(text);
  return v;
}

SettingValue SettingValue::Numbers(std::vector<double> values) {
  SettingValue v;
  v.numbers = std::move(values);
  return v;
}

SettingValue SettingValue::Boolean(bool value) {
  SettingValue v;
  v.text = value ? "true" : "false";
  v.number = value ? 1.0 : 0.0;
  return v;
}

const CaseSetting* FindCaseSetting(const std::string& name) {
  return FindBy(name, &CaseSetting::name);
}
const CaseSetting* FindCaseSettingByFlag(const std::string& flag) {
  return FindBy(flag, &CaseSetting::flag);
}
const CaseSetting* FindCaseSettingByFileKey(const std::string& file_key) {
  return FindBy(file_key, &CaseSetting::file_key);
}
const CaseSetting* FindCaseSettingByPython(const std::string& keyword) {
  return FindBy(keyword, &CaseSetting::python);
}
const CaseSetting* FindCaseSettingBySweepKey(const std::string& sweep_key) {
  return FindBy(sweep_key, &CaseSetting::sweep_key);
}

std::vector<std::string> CaseSettingKeysOfSection(const std::string& section) {
  std::vector<std::string> keys;
  const std::string prefix = section + ".";
  for (const CaseSetting& s : CaseSettings()) {
    if (s.file_key.rfind(prefix, 0) != 0) continue;
    const std::string key = s.file_key.substr(prefix.size());
    if (key.find('.') == std::string::npos) keys.push_back(key);
  }
  return keys;
}

std::string SettingLabel(const CaseSetting& setting) {
  return setting.file_key.empty() ? setting.name : setting.file_key;
}

InvalidSettingValue::InvalidSettingValue(const CaseSetting& setting, const std::string& message)
    : std::invalid_argument(message), setting_(setting.name) {}

namespace {

// A bound as written in a range: integers in full ("1000000"), others round-tripping.
std::string BoundText(double value) {
  if (value == std::floor(value) && std::fabs(value) < 1e15) {
    return std::to_string(static_cast<long long>(value));
  }
  return FormatNumber(value);
}

}  // namespace

std::string SettingRangeText(const CaseSetting& s) {
  if (s.type == SettingType::kName) return "one of " + Join(s.choices());
  if (!IsNumeric(s.type)) return "";
  const bool low = s.minimum > -1e308;
  const bool high = s.maximum < 1e308;
  const std::string lo = BoundText(s.minimum);
  const std::string hi = BoundText(s.maximum);
  if (low && high && s.minimum_excluded && s.maximum_excluded) return "in (" + lo + ", " + hi + ")";
  std::string text;
  if (low) text = (s.minimum_excluded ? "> " : ">= ") + lo;
  if (high) text += (text.empty() ? "" : " and ") + std::string(s.maximum_excluded ? "< " : "<= ") + hi;
  return text;
}

SettingValue CheckSettingValue(const CaseSetting& s, SettingValue v) {
  const std::string expected = "must be " + Expected(s);
  switch (s.type) {
    case SettingType::kName: {
      const std::vector<std::string>& names = s.choices();
      if (std::find(names.begin(), names.end(), v.text) == names.end()) Refuse(s, v, expected);
      break;
    }
    case SettingType::kText:
      if (v.text.empty()) Refuse(s, v, expected);
      try {  // the text is parsed by the apply function: a scratch case tells a bad one
        ClosedLoopCase scratch;
        s.apply(scratch, v);
      } catch (const std::invalid_argument& error) {
        Refuse(s, v, error.what());
      }
      break;
    case SettingType::kBoolean:
      if (v.text != "true" && v.text != "false") Refuse(s, v, expected);
      v.number = v.text == "true" ? 1.0 : 0.0;
      break;
    case SettingType::kReal:
    case SettingType::kInteger:
      if (!v.text.empty() && v.text != FormatNumber(v.number)) {
        const NumberKind kind = s.type == SettingType::kReal ? NumberKind::kReal
                                : s.minimum >= 0.0          ? NumberKind::kUnsigned
                                                            : NumberKind::kInteger;
        if (!CheckNumberText(v.text, kind).empty()) Refuse(s, v, expected);
        v.number = std::strtod(v.text.c_str(), nullptr);
      }
      if (!InRange(s, v.number)) Refuse(s, v, expected);
      break;
    case SettingType::kVector:
    case SettingType::kTable: {
      if (v.numbers.empty() && !v.text.empty()) {
        const std::optional<std::vector<double>> numbers = NumbersOfText(v.text);
        if (!numbers) Refuse(s, v, expected);
        v.numbers = *numbers;
      }
      if (v.numbers.empty()) Refuse(s, v, expected);
      if (s.type == SettingType::kTable && v.numbers.size() != s.fields.size()) Refuse(s, v, expected);
      if (s.size == SettingSize::kTwo && v.numbers.size() != 2) Refuse(s, v, "must have 2 entries [a, b]");
      for (double x : v.numbers) {
        if (!InRange(s, x)) Refuse(s, v, expected);
      }
      break;
    }
  }
  return v;
}

SettingValue ParseSettingText(const CaseSetting& setting, const std::string& text) {
  SettingValue value = SettingValue::Text(text);
  if (setting.type == SettingType::kReal || setting.type == SettingType::kInteger) {
    value.number = std::nan("");  // CheckSettingValue parses the text
  }
  return CheckSettingValue(setting, std::move(value));
}

ClosedLoopCase ApplyGivenSettings(ClosedLoopCase spec, const std::vector<GivenSetting>& given) {
  int top_layer = 0;
  for (const GivenSetting& g : given) top_layer = std::max(top_layer, g.layer);
  const std::vector<CaseSetting>& table = CaseSettings();
  for (int layer = 0; layer <= top_layer; ++layer) {
    for (const CaseSetting& setting : table) {
      for (const GivenSetting& g : given) {
        if (g.layer == layer && g.setting == &setting) setting.apply(spec, g.value);
      }
    }
  }
  return spec;
}

void RequireSettingsRead(const ClosedLoopCase& spec, const std::vector<GivenSetting>& given) {
  RequireNoExclusions(given);
  for (const GivenSetting* g : InEffect(given)) {
    if (const SettingCondition* failed = FailedCondition(*g, spec)) {
      RefuseUnread(*g, *failed, spec, given);
    }
  }
}

void RequireSettingsReadByRun(const std::vector<ClosedLoopCase>& run,
                              const std::vector<GivenSetting>& given) {
  RequireNoExclusions(given);
  if (run.empty()) return;
  for (const GivenSetting* g : InEffect(given)) {
    const bool read = std::any_of(run.begin(), run.end(), [g](const ClosedLoopCase& c) {
      return FailedCondition(*g, c) == nullptr;
    });
    if (!read) RefuseUnread(*g, *FailedCondition(*g, run.front()), run.front(), given);
  }
}

std::string SettingGroupText(SettingGroup group) {
  switch (group) {
    case SettingGroup::kRun: return "the run's times and initial values";
    case SettingGroup::kLoop: return "the closed loop's integrator";
    case SettingGroup::kLookahead: return "a lookahead simulation";
    case SettingGroup::kPrediction: return "the Newton-flow prediction (T, preview, dg/du)";
    case SettingGroup::kGain: return "the controller gain";
    case SettingGroup::kControllerVariant:
      return "the controller variants (law, Newton step, input box)";
    case SettingGroup::kSampledData: return "sampled data (sample period, noise, delay)";
  }
  return "unknown";
}

void RequireSettingGroups(const std::vector<GivenSetting>& given,
                          const std::vector<SettingGroup>& groups, const std::string& why) {
  for (const GivenSetting& g : given) {
    if (std::find(groups.begin(), groups.end(), g.setting->group) != groups.end()) continue;
    const std::string message = SettingLabel(*g.setting) + " = " + ShownValue(*g.setting, g.value) +
                                ": " + why + " (" + SettingGroupText(g.setting->group) +
                                "); drop it";
    throw InvalidSettingValue(*g.setting, WithOrigin(g, message));
  }
}

std::string SettingHelpText(const CaseSetting& s) {
  std::vector<std::string> parts;
  const std::string range = SettingRangeText(s);
  if (!range.empty()) parts.push_back(range);
  if (!s.unit.empty()) parts.push_back("unit " + s.unit);
  parts.push_back("default " + s.default_value + ", from " + s.default_source);
  return s.help + " (" + Join(parts, "; ") + ")";
}

std::string CaseSettingsMarkdownTable() {
  const auto code = [](const std::string& text) { return text.empty() ? "" : "`" + text + "`"; };
  // A "|" in a cell (the help's "|u_i| <= U") would end the cell: escaped.
  const auto cell = [](std::string text) {
    for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) {
      text.replace(at, 1, "\\|");
    }
    return text;
  };
  std::string table =
      "| setting | case file | flag | Python | sweep | type and range | unit | default | "
      "applies to | read when | excludes, replaces | help |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto codes = [&code](const std::vector<std::string>& names) {
    std::vector<std::string> coded;
    for (const std::string& name : names) coded.push_back(code(name));
    return Join(coded);
  };
  for (const CaseSetting& s : CaseSettings()) {
    std::vector<std::string> when;
    for (const SettingCondition& c : s.read_when) when.push_back(c.text);
    std::vector<std::string> relations;
    if (!s.excludes.empty()) relations.push_back("excludes " + codes(s.excludes));
    if (!s.replaces.empty()) relations.push_back("replaces " + codes(s.replaces));
    std::string type = SettingTypeName(s.type);
    const std::string range = SettingRangeText(s);
    if (!range.empty()) type += ", " + range;
    if (s.type == SettingType::kTable) type += " {" + Join(s.fields) + "}";
    table += "| " + code(s.name) + " | " + code(s.file_key) + " | " + code(s.flag) + " | " +
             code(s.python) + " | " + code(s.sweep_key) + " | " + type + " | " + s.unit +
             " | " + s.default_value + " (" + s.default_source + ") | " + s.applies_to + " | " +
             cell(when.empty() ? "always" : Join(when, "; ")) + " | " + Join(relations, "; ") +
             " | " + cell(s.help) + " |\n";
  }
  return table;
}

}  // namespace lookahead
