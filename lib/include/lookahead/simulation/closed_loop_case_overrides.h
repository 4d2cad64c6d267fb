#pragma once
/// @file
/// Settings that replace a tracking case's own (the study contract's shared flags --T, --alpha,
/// --loop-integrator, --dt, ...), applied the same way by the study executables, the case-file
/// programs and library users (Python, sweeps).

#include <optional>
#include <string>
#include <vector>

#include "lookahead/integrators/integrator_config.h"

namespace lookahead {

// Declared only: this header is included by every study's command line (study_options.h),
// which need not parse the case's headers (Eigen, the controller).
struct ClosedLoopCase;

/// Each member, when set, replaces the case's setting; unset members leave it alone.
struct CaseOverrides {
  std::optional<std::string> loop_integrator;       ///< loop.name
  std::optional<std::string> lookahead_integrator;  ///< lookahead.name
  /// The loop step: loop.step_size (step_count cleared), or the sample period of a
  /// sampled-data case.
  std::optional<double> dt;
  std::optional<int> lookahead_steps;  ///< lookahead.step_count (step_size cleared)
  /// loop.rtol and lookahead.rtol, of those that read tolerances (IntegratorReadsTolerances).
  std::optional<double> rtol;
  std::optional<double> atol;  ///< loop.atol and lookahead.atol, likewise
  std::optional<std::string> sensitivity;  ///< the derivative method
  std::optional<std::string> preview;      ///< "t+T" or "t"
  std::optional<double> T;                 ///< the horizon
  std::optional<double> alpha;             ///< a constant alpha (replaces a schedule)

  /// True when no member is set.
  bool empty() const;
};

/// `config` with the loop overrides: name (an adaptive name drops the fixed-step settings, a
/// fixed-step name the tolerances), rtol, atol when the scheme reads them (dt is applied by ApplyCaseOverrides, which knows about sampled data).
IntegratorConfig ApplyLoopOverrides(IntegratorConfig config, const CaseOverrides& overrides);

/// `config` with the lookahead overrides: name (an adaptive name drops the fixed-step
/// settings, a fixed-step name the tolerances), step_count from lookahead_steps (clearing step_size; kept for an adaptive scheme
/// so that validating the config refuses it rather than ignoring it), rtol, atol when the
/// scheme reads them.
IntegratorConfig ApplyLookaheadOverrides(IntegratorConfig config, const CaseOverrides& overrides);

/// The case with every override applied (the label is kept). Nothing is validated here: a
/// setting the case cannot take is refused by ValidateClosedLoopCase, never dropped (e.g. a dt
/// given with an adaptive loop integrator stays set as its step_size).
ClosedLoopCase ApplyCaseOverrides(ClosedLoopCase spec, const CaseOverrides& overrides);

/// The integrators a case runs: its loop's, and its lookahead's unless the derivative method
/// is "analytic" (which integrates nothing).
std::vector<std::string> IntegratorsRunBy(const ClosedLoopCase& spec);

/// The rule "a tolerance is read only by an adaptive integrator", for a run of the given
/// integrators (IntegratorsRunBy of each case): rtol and atol overrides are honoured where
/// they are read and refused when none of them reads them (never silently unused).
/// @throws std::invalid_argument "rtol = 1e+12: every integrator of this run is fixed-step
///   (rk4, euler) and reads no tolerance; ..." naming the setting and its value.
void RequireToleranceOverridesRead(const CaseOverrides& overrides,
                                   const std::vector<std::string>& integrators);

}  // namespace lookahead
