#pragma once
/// @file
/// Settings that replace a tracking case's own (the study flags --T, --alpha,
/// --loop-integrator, --dt, ..., Python's run_case keywords, a sweep's grid point), applied the
/// same way by every front-end: entries of the settings schema (case_settings.h) with values.

#include <string>
#include <vector>

#include "lookahead/simulation/case_settings.h"

namespace lookahead {

struct ClosedLoopCase;

/// The settings given over a case, each an entry of the schema with its checked value and
/// where it came from. Setting one again replaces its value.
class CaseOverrides {
 public:
  /// Sets a setting, replacing an earlier value of it.
  /// @param name an entry of CaseSettings(). @param value checked by CheckSettingValue.
  /// @param origin where it came from, for messages ("--alpha").
  /// @throws std::invalid_argument for an unknown name; InvalidSettingValue for a bad value.
  void Set(const std::string& name, SettingValue value, std::string origin = "");
  /// The value of `name`; nullptr when not given.
  const SettingValue* Find(const std::string& name) const;
  /// True when `name` is given.
  bool Has(const std::string& name) const { return Find(name) != nullptr; }
  /// True when no setting is given.
  bool empty() const { return given_.empty(); }
  /// The given settings in the order they were set, as the overrides' layer (1).
  const std::vector<GivenSetting>& given() const { return given_; }

 private:
  std::vector<GivenSetting> given_;
};

/// The case with every override applied in schema order (ApplyGivenSettings; the label is
/// kept). Nothing is validated here: ValidateClosedLoopCase and RequireSettingsRead refuse what
/// the case cannot take or would not read.
ClosedLoopCase ApplyCaseOverrides(ClosedLoopCase spec, const CaseOverrides& overrides);

/// The integrators a case runs: its loop's, and its lookahead's unless the derivative method
/// is "analytic" (which integrates nothing).
std::vector<std::string> IntegratorsRunBy(const ClosedLoopCase& spec);

}  // namespace lookahead
