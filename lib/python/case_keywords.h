#pragma once
/// @file
/// The keywords of lookahead.run_case, derived from the settings schema (case_settings.h):
/// every entry with a Python keyword is accepted, converted by the entry's type and checked
/// by CheckSettingValue, so that a bad value gives the schema's text after "keyword NAME: ".

#include <pybind11/pybind11.h>

#include <string>

#include "lookahead/simulation/case_settings.h"
#include "lookahead/simulation/closed_loop_case_overrides.h"

namespace lookahead::python {

namespace py = pybind11;

/// A keyword's Python value as a checked value of `setting`: a real takes an int or a float
/// (or an object with __float__), an integer an int (or __index__), a boolean a bool, a name
/// or text a str, an array a sequence of numbers (or one number where it stands for every
/// entry), a table a dict of its fields or a sequence of them in order.
/// @throws py::type_error for a value of the wrong Python type, with the schema's text
///   "keyword alpha: controller.alpha = 'abc': must be a number > 0";
///   InvalidSettingValue (a ValueError) with the origin before it for a bad value.
SettingValue KeywordSettingValue(const CaseSetting& setting, py::handle value);

/// The keywords as overrides of the layer over the case file, each with the origin
/// "keyword NAME". @throws py::type_error for an unknown keyword, listing the valid ones;
///   as KeywordSettingValue for a bad value.
CaseOverrides KeywordOverrides(const py::kwargs& keywords);

/// One line per keyword of the schema, in schema order: "alpha: real, > 0, 1/s; default 1
/// (the paper (Section III)); controller gain alpha ...", for run_case's docstring.
std::string KeywordDocLines();

/// Adds lookahead.case_settings(): the schema as a list of dicts.
void BindCaseSettings(py::module_& module);

}  // namespace lookahead::python
