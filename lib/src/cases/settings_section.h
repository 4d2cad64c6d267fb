#pragma once
// The settings of a case-file table read by the settings schema (case_settings.h): every entry
// whose case-file key lies in the table is read by its type, checked by CheckSettingValue and
// recorded as a given setting of layer 0 with its origin "FILE:LINE:COLUMN". The key lists of
// the tables (Finish) come from the schema too (CaseSettingKeysOfSection).

#include <string>
#include <vector>

#include "lookahead/simulation/case_settings.h"
#include "section_reader.h"

namespace lookahead::cases_internal {

/// The plant's dimensions, for the sizes of vector settings.
struct SettingSizes {
  int states = 0;  ///< n: simulation.x0
  int inputs = 0;  ///< k: simulation.u0, controller.input_limits.lower/upper
};

/// Reads every schema setting of `table` (its path is the section: "controller", "loop",
/// "controller.input_limits") into `settings`. A kTable setting (alpha_schedule) is read from
/// its sub-table with its fields. An entry whose default is "required" must be present unless
/// its key is in `not_required`.
/// @throws CaseFileError at the value: the schema's text ("controller.alpha = -1: must be a
///   number > 0", "controller.alpha = \"abc\": must be a number > 0"), a wrong dimension
///   ("simulation.x0 = [1, 2, 3]: wrong dimension: 3 entries; must be 2"), or a missing
///   required key at the table.
void ReadSettingsOfTable(SectionReader& table, const SettingSizes& sizes,
                         std::vector<GivenSetting>& settings,
                         const std::vector<std::string>& not_required = {});

/// The keys `table` may hold: its settings (CaseSettingKeysOfSection) and the structural keys
/// that are not settings (`structural`: controller.kind, the input_limits table, ...).
std::vector<std::string> KeysOfTable(const std::string& section,
                                     const std::vector<std::string>& structural = {});

}  // namespace lookahead::cases_internal
