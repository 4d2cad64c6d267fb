// run_case's keywords from the settings schema: conversion by the entry's type, the schema's
// messages, the generated docstring lines and lookahead.case_settings().
#include "case_keywords.h"

#include <pybind11/stl.h>

#include <string>
#include <vector>

namespace lookahead::python {

namespace {

bool IsBool(py::handle value) { return PyBool_Check(value.ptr()) != 0; }
bool IsText(py::handle value) { return PyUnicode_Check(value.ptr()) != 0; }

// A real number of Python: an int or a float, or an object with __float__ (NumPy scalars);
// not a bool, a complex number or a str.
bool IsReal(py::handle value) {
  if (IsBool(value) || IsText(value) || PyComplex_Check(value.ptr())) return false;
  return PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr()) ||
         py::hasattr(value, "__float__");
}

// An integer of Python: an int or an object with __index__ (NumPy integers); not a bool.
bool IsInteger(py::handle value) {
  if (IsBool(value)) return false;
  return PyLong_Check(value.ptr()) || py::hasattr(value, "__index__");
}

bool IsSequence(py::handle value) {
  return !IsText(value) && PySequence_Check(value.ptr()) != 0;
}

// "must be a number > 0": the schema's text for what the entry takes, read from the refusal
// of a value that can never pass (text for a text entry must not be empty).
std::string ExpectedText(const CaseSetting& setting) {
  const bool text_entry = setting.type == SettingType::kText;
  const std::string sentinel = text_entry ? "" : "\x01";
  const bool quoted = text_entry || setting.type == SettingType::kName;
  const std::string shown = quoted ? "\"" + sentinel + "\"" : sentinel;
  try {
    CheckSettingValue(setting, SettingValue::Text(sentinel));
  } catch (const InvalidSettingValue& refusal) {
    const std::string prefix = SettingLabel(setting) + " = " + shown + ": ";
    const std::string message = refusal.what();
    if (message.rfind(prefix, 0) == 0) return message.substr(prefix.size());
    return message;
  }
  return "must be a " + SettingTypeName(setting.type);
}

std::string Origin(const CaseSetting& setting) { return "keyword " + setting.python; }

[[noreturn]] void RefuseType(const CaseSetting& setting, py::handle value) {
  throw py::type_error(Origin(setting) + ": " + SettingLabel(setting) + " = " +
                       py::repr(value).cast<std::string>() + ": " + ExpectedText(setting));
}

double RealOf(const CaseSetting& setting, py::handle value) {
  if (!IsReal(value)) RefuseType(setting, value);
  return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
}

// An array's entries, each a real number; one number for an entry where it stands for all.
std::vector<double> NumbersOf(const CaseSetting& setting, py::handle value) {
  if (setting.number_fills_vector && IsReal(value)) return {RealOf(setting, value)};
  if (!IsSequence(value)) RefuseType(setting, value);
  std::vector<double> numbers;
  for (py::handle entry : py::reinterpret_borrow<py::sequence>(value)) {
    if (!IsReal(entry)) RefuseType(setting, value);
    numbers.push_back(RealOf(setting, entry));
  }
  return numbers;
}

// A table's entries in the order of its fields: a dict with exactly those keys, or a sequence.
std::vector<double> TableOf(const CaseSetting& setting, py::handle value) {
  if (!PyDict_Check(value.ptr())) return NumbersOf(setting, value);
  const py::dict table = py::reinterpret_borrow<py::dict>(value);
  if (table.size() != setting.fields.size()) RefuseType(setting, value);
  std::vector<double> numbers;
  for (const std::string& field : setting.fields) {
    if (!table.contains(field)) RefuseType(setting, value);
    numbers.push_back(RealOf(setting, table[field.c_str()]));
  }
  return numbers;
}

SettingValue UncheckedValue(const CaseSetting& setting, py::handle value) {
  switch (setting.type) {
    case SettingType::kReal: return SettingValue::Number(RealOf(setting, value));
    case SettingType::kInteger: {
      if (!IsInteger(value)) RefuseType(setting, value);
      // The integer's digits, exactly (a seed may exceed 2^53); CheckSettingValue reads them.
      SettingValue v = SettingValue::Text(py::str(py::int_(
          py::reinterpret_borrow<py::object>(value))).cast<std::string>());
      v.number = std::strtod(v.text.c_str(), nullptr);
      return v;
    }
    case SettingType::kBoolean:
      if (!IsBool(value)) RefuseType(setting, value);
      return SettingValue::Boolean(value.cast<bool>());
    case SettingType::kName:
    case SettingType::kText:
      if (!IsText(value)) RefuseType(setting, value);
      return SettingValue::Text(value.cast<std::string>());
    case SettingType::kVector: return SettingValue::Numbers(NumbersOf(setting, value));
    case SettingType::kTable: return SettingValue::Numbers(TableOf(setting, value));
  }
  RefuseType(setting, value);
}

std::vector<std::string> KeywordNames() {
  std::vector<std::string> names;
  for (const CaseSetting& setting : CaseSettings()) {
    if (!setting.python.empty()) names.push_back(setting.python);
  }
  return names;
}

std::string Joined(const std::vector<std::string>& names, const char* separator) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : separator) + name;
  return text;
}

py::object ColumnOrNone(const std::string& text) {
  return text.empty() ? py::object(py::none()) : py::object(py::str(text));
}

py::dict SettingDict(const CaseSetting& s) {
  std::vector<std::string> read_when;
  for (const SettingCondition& condition : s.read_when) read_when.push_back(condition.text);
  py::dict row;
  row["name"] = s.name;
  row["file_key"] = ColumnOrNone(s.file_key);
  row["flag"] = ColumnOrNone(s.flag);
  row["python"] = ColumnOrNone(s.python);
  row["sweep_key"] = ColumnOrNone(s.sweep_key);
  row["type"] = SettingTypeName(s.type);
  row["range"] = SettingRangeText(s);
  row["unit"] = s.unit;
  row["default"] = s.default_value;
  row["default_source"] = s.default_source;
  row["applies_to"] = s.applies_to;
  row["read_when"] = read_when;
  row["excludes"] = s.excludes;
  row["replaces"] = s.replaces;
  row["help"] = s.help;
  return row;
}

}  // namespace

SettingValue KeywordSettingValue(const CaseSetting& setting, py::handle value) {
  SettingValue unchecked = UncheckedValue(setting, value);
  try {
    return CheckSettingValue(setting, std::move(unchecked));
  } catch (const InvalidSettingValue& refusal) {
    throw InvalidSettingValue(setting, Origin(setting) + ": " + refusal.what());
  }
}

CaseOverrides KeywordOverrides(const py::kwargs& keywords) {
  CaseOverrides overrides;
  for (const auto& [key, value] : keywords) {
    const std::string keyword = py::str(key).cast<std::string>();
    const CaseSetting* setting = FindCaseSettingByPython(keyword);
    if (setting == nullptr) {
      throw py::type_error("run_case: unknown keyword '" + keyword + "'; the keywords are " +
                           Joined(KeywordNames(), ", "));
    }
    overrides.Set(setting->name, KeywordSettingValue(*setting, value), Origin(*setting));
  }
  return overrides;
}

std::string KeywordDocLines() {
  std::string lines;
  for (const CaseSetting& s : CaseSettings()) {
    if (s.python.empty()) continue;
    std::string type = SettingTypeName(s.type);
    const std::string range = SettingRangeText(s);
    if (!range.empty()) type += ", " + range;
    if (s.type == SettingType::kTable) type += " {" + Joined(s.fields, ", ") + "}";
    if (!s.unit.empty()) type += " [" + s.unit + "]";
    std::vector<std::string> when;
    for (const SettingCondition& condition : s.read_when) when.push_back(condition.text);
    lines += "  " + s.python + ": " + type + "; default " + s.default_value + " (" +
             s.default_source + "); " + s.help +
             (when.empty() ? "" : "; read when " + Joined(when, " and ")) + "\n";
  }
  return lines;
}

void BindCaseSettings(py::module_& module) {
  module.def(
      "case_settings",
      [] {
        py::list rows;
        for (const CaseSetting& setting : CaseSettings()) rows.append(SettingDict(setting));
        return rows;
      },
      "The settings schema (lookahead::CaseSettings()): one dict per setting of a closed-loop "
      "case, in the order they are applied, with the keys name, file_key (the case file's "
      "dotted key), flag (the programs' flag), python (run_case's keyword), sweep_key (the "
      "sweep's grid field) -- None where that front-end does not offer it --, type (real, "
      "integer, boolean, name, text, array, table), range, unit, default, default_source, "
      "applies_to, read_when (the conditions under which a case reads it), excludes (the "
      "settings it may not be given with) and help.");
}

}  // namespace lookahead::python
