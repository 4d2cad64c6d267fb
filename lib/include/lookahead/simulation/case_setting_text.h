#pragma once
/// @file
/// The text a front-end needs to refuse a value it could not even parse as the setting's type
/// (a case file's string where a number belongs): what the setting must be, in the words of
/// CheckSettingValue's messages, so that a wrong type reads like a bad value.

#include <string>

#include "lookahead/simulation/case_settings.h"

namespace lookahead {

/// What a value of the setting must be: "a number > 0", "an integer >= 1 and <= 1000000",
/// "true or false", "one of lu, damped, pinv", "an array of numbers", "a table of numbers
/// {initial, final, ramp_time}, each >= 0".
/// @param setting the entry.
std::string SettingExpectedText(const CaseSetting& setting);

/// The refusal of a value the front-end shows as `shown` (as written: "\"abc\"", "[1, true]"):
/// "controller.alpha = \"abc\": must be a number > 0".
/// @param setting the entry. @param shown the value as the user wrote it.
/// @param why what is wrong; "" for "must be " + SettingExpectedText(setting).
InvalidSettingValue SettingRefusal(const CaseSetting& setting, const std::string& shown,
                                   const std::string& why = "");

}  // namespace lookahead
