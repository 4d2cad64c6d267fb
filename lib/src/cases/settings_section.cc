#include "settings_section.h"

#include <algorithm>
#include <string>

#include "lookahead/core/validation.h"
#include "lookahead/simulation/case_setting_text.h"

namespace lookahead::cases_internal {
namespace {

bool IsTomlNumber(const TomlNode& node) {
  return node.kind == TomlNode::Kind::kInteger || node.kind == TomlNode::Kind::kFloat;
}

double NumberOfNode(const TomlNode& node) {
  return node.kind == TomlNode::Kind::kInteger ? static_cast<double>(node.integer) : node.number;
}

// The value as written in the file, for messages: "\"abc\"", "[0.1, true]", "{initial = 1}".
std::string WrittenText(const TomlNode& node) {
  switch (node.kind) {
    case TomlNode::Kind::kString: return "\"" + node.text + "\"";
    case TomlNode::Kind::kInteger: return std::to_string(node.integer);
    case TomlNode::Kind::kFloat: return FormatNumber(node.number);
    case TomlNode::Kind::kBoolean: return node.boolean ? "true" : "false";
    case TomlNode::Kind::kDateTime: return "a date/time";
    case TomlNode::Kind::kArray: {
      std::string text;
      for (const TomlNode& item : node.items) text += (text.empty() ? "" : ", ") + WrittenText(item);
      return "[" + text + "]";
    }
    case TomlNode::Kind::kTable: {
      std::string text;
      for (const TomlMember& m : node.members) {
        text += (text.empty() ? "" : ", ") + m.key + " = " + WrittenText(m.value);
      }
      return "{" + text + "}";
    }
  }
  return "";
}

// A number (kReal, kInteger): the TOML number with its text, else the written text, which
// CheckSettingValue refuses with the setting's expected type.
SettingValue NumberValue(const TomlNode& node) {
  SettingValue value = SettingValue::Text(WrittenText(node));
  if (IsTomlNumber(node)) value.number = NumberOfNode(node);
  return value;
}

// An array of numbers (or one number when it fills the vector).
SettingValue VectorValue(const CaseSetting& s, const TomlNode& node) {
  if (IsTomlNumber(node) && s.number_fills_vector) return SettingValue::Numbers({NumberOfNode(node)});
  if (node.kind != TomlNode::Kind::kArray) throw SettingRefusal(s, WrittenText(node));
  std::vector<double> numbers;
  for (const TomlNode& item : node.items) {
    if (!IsTomlNumber(item)) throw SettingRefusal(s, WrittenText(node));
    numbers.push_back(NumberOfNode(item));
  }
  SettingValue value = SettingValue::Numbers(numbers);
  if (numbers.empty()) value.text = "[]";
  return value;
}

// The fields of a kTable setting, each a number; the sub-table's keys are exactly the fields.
SettingValue TableValue(const CaseSetting& s, SectionReader& table, const TomlNode& node) {
  std::vector<double> numbers;
  for (const std::string& field : s.fields) {
    const TomlNode& entry = table.Require(field);
    if (!IsTomlNumber(entry)) throw SettingRefusal(s, WrittenText(node));
    numbers.push_back(NumberOfNode(entry));
  }
  table.Finish(s.fields);
  SettingValue value = SettingValue::Numbers(numbers);
  value.text = WrittenText(node);
  return value;
}

SettingValue ValueOfNode(const CaseSetting& s, const TomlNode& node) {
  switch (s.type) {
    case SettingType::kReal:
    case SettingType::kInteger: return NumberValue(node);
    case SettingType::kBoolean:
      return node.kind == TomlNode::Kind::kBoolean ? SettingValue::Boolean(node.boolean)
                                                   : SettingValue::Text(WrittenText(node));
    case SettingType::kName:
    case SettingType::kText:
      if (node.kind != TomlNode::Kind::kString) throw SettingRefusal(s, WrittenText(node));
      return SettingValue::Text(node.text);
    case SettingType::kVector: return VectorValue(s, node);
    case SettingType::kTable: break;  // read by TableValue
  }
  throw SettingRefusal(s, WrittenText(node));
}

// The number of entries a vector setting must have; -1 when any.
int RequiredSize(const CaseSetting& s, const SettingSizes& sizes) {
  switch (s.size) {
    case SettingSize::kStateDimension: return sizes.states;
    case SettingSize::kInputDimension: return sizes.inputs;
    case SettingSize::kTwo: return 2;
    case SettingSize::kAny: return -1;
  }
  return -1;
}

void RequireSize(const CaseSetting& s, const TomlNode& node, const SettingValue& value,
                 const SettingSizes& sizes) {
  const int size = RequiredSize(s, sizes);
  if (s.type != SettingType::kVector || size < 0 || node.kind != TomlNode::Kind::kArray) return;
  if (static_cast<int>(value.numbers.size()) == size) return;
  throw SettingRefusal(s, WrittenText(node),
                       "wrong dimension: " + std::to_string(value.numbers.size()) +
                           " entries; must be " + std::to_string(size));
}

// The key of `s` in the table `path`; "" when its key lies elsewhere (or in a sub-table).
std::string KeyIn(const CaseSetting& s, const std::string& path) {
  const std::string prefix = path + ".";
  if (s.file_key.rfind(prefix, 0) != 0) return "";
  const std::string key = s.file_key.substr(prefix.size());
  return key.find('.') == std::string::npos ? key : "";
}

void ReadOne(SectionReader& table, const CaseSetting& s, const std::string& key,
             const SettingSizes& sizes, std::vector<GivenSetting>& settings) {
  const TomlNode* node = table.Find(key);
  if (node == nullptr) return;
  try {
    SettingValue value;
    if (s.type == SettingType::kTable) {
      if (node->kind != TomlNode::Kind::kTable) throw SettingRefusal(s, WrittenText(*node));
      SectionReader fields = *table.OptionalTable(key);
      value = TableValue(s, fields, *node);
    } else {
      value = ValueOfNode(s, *node);
    }
    value = CheckSettingValue(s, std::move(value));
    RequireSize(s, *node, value, sizes);
    settings.push_back({&s, std::move(value), FormatSourceLocation(table.source(), node->position), 0});
  } catch (const InvalidSettingValue& error) {
    table.Fail(*node, key, error.what());
  }
}

}  // namespace

void ReadSettingsOfTable(SectionReader& table, const SettingSizes& sizes,
                         std::vector<GivenSetting>& settings,
                         const std::vector<std::string>& not_required) {
  for (const CaseSetting& s : CaseSettings()) {
    const std::string key = KeyIn(s, table.path());
    if (key.empty()) continue;
    const bool optional =
        std::find(not_required.begin(), not_required.end(), key) != not_required.end();
    if (s.default_value == "required" && !optional) table.Require(key);
    ReadOne(table, s, key, sizes, settings);
  }
}

std::vector<std::string> KeysOfTable(const std::string& section,
                                     const std::vector<std::string>& structural) {
  std::vector<std::string> keys = CaseSettingKeysOfSection(section);
  keys.insert(keys.end(), structural.begin(), structural.end());
  return keys;
}

}  // namespace lookahead::cases_internal
