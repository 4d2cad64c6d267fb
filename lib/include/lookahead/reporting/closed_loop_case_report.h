#pragma once
/// @file
/// The study contract's shapes for a tracking case (reporting layer): its summary.json entry,
/// its CSV time series and the overrides a program was given.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/closed_loop_case_overrides.h"

namespace lookahead {

/// {"label", "params": {...}, "metrics": {...}} with the keys: params plant, T, alpha
/// (and alpha0, ramp_time for a ramp), preview, loop_integrator, lookahead_integrator, dt,
/// lookahead_steps, derivative_method, rtol, atol, t_final, law, newton, newton_damping,
/// newton_cutoff, input_limits, barrier_gamma (and, only when set, model, measurement_noise
/// {standard_deviation, seed}, input_delay_samples); metrics error_integral, error_window,
/// mean_abs_error, max_abs_output, final_output, diverged, divergence_time, divergence_reason,
/// status (RunStatusName: completed, diverged, solver_failure, ...), peak_abs_input,
/// peak_abs_input_rate, input_limit_violation, min_reciprocal_condition, plus statistics.
nlohmann::json ClosedLoopCaseToJson(const ClosedLoopCaseRun& run);

/// CSV with a header row: t, x1..xn, u1..uk, y1..yp, r1..rk, error (|r - y|), udot1..udotk.
void WriteClosedLoopCaseCsv(const ClosedLoopCaseRun& run, const std::filesystem::path& path);

/// The members of `overrides` that are set, by the flag's name without dashes ("T",
/// "loop_integrator"); an empty object when none is.
nlohmann::json CaseOverridesToJson(const CaseOverrides& overrides);

/// A setting's value as JSON by its type: a number, an integer, a boolean, a string or an array.
nlohmann::json SettingValueToJson(const CaseSetting& setting, const SettingValue& value);

/// A case file's label with the settings that replaced the file's marked after it:
/// "T = 0.2, alpha = 8 (overridden: alpha = 1e+06)". A file's label is free text that may state
/// the file's settings; it is not regenerated (it need not name them), it is marked, so that
/// the summary, the table and the CSV name never state settings other than those run. `given`
/// maps a setting to its value (CaseOverridesToJson(), and the controller flags' settings);
/// empty: the label unchanged.
std::string MarkOverriddenLabel(const std::string& label, const nlohmann::json& given);

}  // namespace lookahead
