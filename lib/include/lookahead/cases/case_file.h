#pragma once
/// @file
/// Case files: one TOML file describes one tracking case (plant, reference, controller, loop
/// and lookahead integrators, simulation) and the settings of its analyses, so that a user runs
/// the toolkit's questions (track, boundary, compare) on a system without writing C++.
///
/// Sections and keys (data/cases/README.md has the full table):
///   label                      optional, the case's label (default: the file's stem)
///   [plant]        type = lti | position | inverted-pendulum | unicycle-point-ahead |
///                  single-integrator | memoryless-cubic | memoryless-tanh |
///                  memoryless-coupled | expression, and the type's parameters
///   [reference]    type = constant | ramp | sinusoid | sum | expression, and its parameters
///   [controller]   T, alpha or alpha_schedule = {initial, final, ramp_time}, preview
///                  ("t+T" | "t"), derivative_method; the variants: law ("paper" |
///                  "feedforward"), newton ("lu" | "damped" | "pinv"), newton_damping (damped
///                  only), newton_cutoff (pinv only), [controller.input_limits] lower, upper,
///                  gamma (a box kept by the integral control barrier function)
///   [loop], [lookahead]  exactly the IntegratorConfig fields: name, step_size, step_count,
///                  rtol, atol, max_steps, sensitivity_error_control
///   [simulation]   t_final, x0, u0, output_step, sample_period
///   [analysis]     error_window, target, T_range, alpha_range, map_T, map_alpha,
///                  confirmation_t_final
///   controller.kind  "newton-flow" (default) or "nmpc": the NMPC baseline (nmpc_section.h)
///                  with the [nmpc] table (horizon_steps, Q, R, terminal_weight,
///                  max_iterations, tolerance, time_budget, hessian, warm_start,
///                  accept_iteration_limit), the box of [controller.input_limits] (lower,
///                  upper), [lookahead] as the shooting intervals' integrator (fixed-step) and
///                  [simulation] sample_period (required) as their length; the Newton-flow
///                  keys of [controller] are then refused
/// Every unknown key, missing required key, value of the wrong type or dimension, and every
/// setting the case cannot take is refused with a CaseFileError "FILE:LINE:COLUMN: key:
/// message"; the semantic checks are ValidateClosedLoopCase's, reported at the key they concern.
/// The settings of the closed-loop case ([controller], [controller.input_limits], [loop],
/// [lookahead], [simulation], analysis.error_window) are read by the settings schema
/// (case_settings.h): by its types and ranges, refused in its words ("FILE:LINE:COLUMN:
/// controller.alpha = -1: must be a number > 0"), and by its rule that a setting the case would
/// not read is refused; the file's key lists are the schema's (CaseSettingKeysOfSection) and
/// the structural keys (controller.kind, the tables).
///
/// The parser (toml++) and the expression plants (GiNaC, muParser) are compiled into this
/// target's sources only; this header includes neither.

#include <array>
#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lookahead/analysis/case_boundary.h"
#include "lookahead/cases/case_file_error.h"
#include "lookahead/nmpc/nmpc_options.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/closed_loop_case_overrides.h"
#include "lookahead/simulation/memoryless_experiment.h"
#include "lookahead/systems/memoryless_plant.h"

namespace lookahead {

/// The largest case file read, in bytes (1 MiB: 700 times the largest shipped case, room for
/// an LTI plant of 300 states written out). LoadCaseFile checks the size before reading and
/// reads no more; ParseCaseText checks the text.
inline constexpr std::size_t kMaxCaseFileBytes = std::size_t{1} << 20;

/// The [analysis] settings of a case file: what `boundary` searches and maps.
struct CaseAnalysis {
  /// The constant target r of the equilibrium analysed; empty: the value of a constant
  /// [reference] (CaseEquilibriumTarget).
  std::optional<Vector> target;
  BoundaryRange T_range{0.02, 10.0, 240, true};      ///< crossings in T (at the case's alpha)
  BoundaryRange alpha_range{0.1, 100.0, 240, true};  ///< crossings in alpha (at the case's T)
  BoundaryRange map_T{0.02, 3.0, 60, false};         ///< the (T, alpha) stability map's T axis
  BoundaryRange map_alpha{0.2, 20.0, 60, false};     ///< and its alpha axis
  double confirmation_t_final = 60.0;  ///< length of each confirming simulation, > 0
  /// [a, b] of the finite-time Lyapunov exponents `track` reports (lyapunov_exponents in its
  /// summary; ComputeTrackingLyapunovExponents); empty: not computed. 0 <= a < b <= t_final.
  std::optional<std::array<double, 2>> lyapunov_window;
  /// The Floquet multipliers `track` reports (floquet_multipliers in its summary;
  /// ComputeFloquetMultipliers): "loop" (the case's own loop) or "continuous" (z' = F and its
  /// variational equation); empty: not computed. Needs a periodic reference.
  std::optional<std::string> floquet;
};

/// A loaded case file.
struct CaseFile {
  std::string source;  ///< the file name used in messages (the path as given)
  std::string text;    ///< the file's text, echoed into summaries
  /// The tracking case. For a memoryless plant its plant is null and memoryless_plant is set.
  ClosedLoopCase closed_loop;
  /// Set for the memoryless plant types: y = g(u), no state, no lookahead; only the flow
  /// u' = alpha (dg/du)^{-1} (r - g(u)) can run (RunMemorylessFlow).
  std::shared_ptr<const MemorylessPlant> memoryless_plant;
  /// The reference's value when it is constant (type = "constant"), else empty.
  std::optional<Vector> constant_reference;
  /// The [analysis] table: the target, the crossings' ranges and the stability map of `boundary`.
  CaseAnalysis analysis;
  /// controller.kind: "newton-flow" (closed_loop's controller) or "nmpc".
  std::string controller_kind = "newton-flow";
  /// kind "nmpc": the NMPC's options, its box from [controller.input_limits].
  NmpcOptions nmpc;
  /// True for controller.kind = "nmpc": the case runs the NMPC with `nmpc` (RunNmpcCase) rather
  /// than closed_loop's Newton-flow controller.
  bool is_nmpc() const { return controller_kind == "nmpc"; }
  /// The settings of the schema (case_settings.h) the file gives, in schema order, each of
  /// layer 0 with its origin "FILE:LINE:COLUMN" (the value's position): what ApplyCaseOverrides
  /// checks the overrides against (RequireSettingsRead).
  std::vector<GivenSetting> settings;
  /// Each key read from the file (dotted, e.g. "controller.T", "plant.f[1]") and each table
  /// ("plant") with the position of its value.
  std::map<std::string, SourcePosition> positions;

  /// The position of `key`, or of the nearest enclosing table that the file has ("loop" for
  /// "loop.step_size" when the file does not set it), or {0, 0}.
  SourcePosition PositionOf(const std::string& key) const;
  /// A CaseFileError at PositionOf(key).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
};

/// Parses a case file's text. `source_name` names it in messages (e.g. the path).
/// @throws CaseFileError (a std::invalid_argument) on anything wrong, located in the text, and
///   when the text is larger than kMaxCaseFileBytes.
CaseFile ParseCaseText(const std::string& text, const std::string& source_name);

/// Reads and parses the file at `path` (named by the path as given).
/// @throws CaseFileError also when the file cannot be read, is a directory or no regular file
///   (a device such as /dev/zero, a FIFO), or is larger than kMaxCaseFileBytes (position 0:0).
CaseFile LoadCaseFile(const std::filesystem::path& path);

/// The checks of a case of controller.kind = "nmpc" beyond its keys' own (ParseCaseText runs
/// them; run them again after overrides): [simulation] sample_period set, a fixed-step
/// [lookahead], valid [loop] and [lookahead] settings and loop steps, the error window inside
/// the run, the NMPC options (ValidateNmpcOptions).
/// @throws CaseFileError at the key concerned.
void ValidateNmpcCase(const CaseFile& file);

/// The target of the equilibrium analyses: [analysis] target, else a constant reference's
/// value. @throws CaseFileError at [reference] when there is neither (a reference that varies
/// has no equilibrium), or when the target has the wrong dimension.
Vector CaseEquilibriumTarget(const CaseFile& file);

/// The boundary search's settings that come from the case itself: its plant, the equilibrium
/// target (CaseEquilibriumTarget), the equilibrium found from the case's x0 and u0, the final
/// alpha and T. Loops, lookahead, ranges and confirmation are left to the caller.
/// @throws CaseFileError as CaseEquilibriumTarget; std::runtime_error when no equilibrium is found.
CaseBoundarySpec CaseBoundarySpecAtEquilibrium(const CaseFile& file);

/// The flow settings of a memoryless case (alpha, loop, t_final, output_step, u0, the error
/// window's start as window_start; its end must be t_final).
/// @throws CaseFileError at the key when ValidateMemorylessFlowSettings refuses them, or when
///   the file has no memoryless plant.
MemorylessFlowSettings CaseMemorylessFlowSettings(const CaseFile& file);

/// The case file with `overrides` applied to its tracking case (ApplyCaseOverrides), its label
/// marked with them (MarkOverriddenLabel: the file's label may state the settings replaced).
/// The file's settings and the overrides over them must all be read by the resulting case
/// (RequireSettingsRead over file.settings, layer 0, and overrides.given(), layer 1): an
/// override that leaves a key of the file unread (--newton lu over controller.newton_damping)
/// is refused naming the key's FILE:LINE:COLUMN and the flag.
/// @throws InvalidSettingValue "FILE:LINE:COLUMN: controller.newton_damping = 0.1: not read by
///   this case: it is read when controller.newton = "damped", and the case has "lu" (from
///   --newton); drop it or change that".
CaseFile ApplyCaseOverrides(CaseFile file, const CaseOverrides& overrides);

/// {"path": source, "text": text, "controller": {...}}: the file as it was read, and (for a
/// plant with state) the controller variants of its tracking case under their [controller]
/// keys (law, newton, newton_damping, newton_cutoff, input_limits {lower, upper, gamma}; see
/// the README), with any overrides applied; written back into [controller] they read as the
/// same settings.
nlohmann::json CaseFileToJson(const CaseFile& file);

}  // namespace lookahead
