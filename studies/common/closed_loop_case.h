#pragma once
/// @file
/// The study side of a closed-loop case (lookahead/simulation/closed_loop_case.h): the shared
/// flags applied to it, file-name slugs and the stdout table.

#include <string>
#include <vector>

#include "common/study_options.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// Applies the shared flags to a paper case: --loop-integrator, --dt (loop step, or sample
/// period in sampled-data mode), --lookahead-integrator, --lookahead-steps, --rtol, --atol,
/// --sensitivity, --preview, --T, --alpha (a constant alpha replaces the case's schedule).
/// Then the controller variants' flags (ApplyControllerOptions).
ClosedLoopCase ApplyStudyOptions(ClosedLoopCase paper_case, const StudyOptions& options);

/// Applies --law, --newton, --newton-damping, --newton-cutoff, --input-limits (replacing the
/// case's box; one entry is expanded to every input of the case's plant) and --barrier-gamma.
ClosedLoopCase ApplyControllerOptions(ClosedLoopCase c, const StudyOptions& options);

/// Checks every case (ValidateClosedLoopCase) before anything runs or is written; a bad one
/// is reported naming the shared flags the user gave for the part that is wrong:
/// "Invalid command line: --sensitivity analytic (case T = 2): predictor: Invalid ...".
/// @throws std::invalid_argument (a usage error, exit status 2, in RunStudy's validate step).
void ValidateCasesForFlags(const std::vector<ClosedLoopCase>& cases, const StudyOptions& options);

/// Refuses --rtol and --atol when no case has an adaptive loop or lookahead integrator, where
/// they would change nothing (a setting is honoured or refused, never ignored).
/// @throws std::invalid_argument naming the flag and the integrators (a usage error).
void RequireToleranceFlagsUsed(const std::vector<ClosedLoopCase>& cases,
                               const StudyOptions& options);

/// Refuses --barrier-gamma when no case has input limits (it would change nothing).
/// @throws std::invalid_argument naming the flag (a usage error).
void RequireBarrierGammaUsed(const std::vector<ClosedLoopCase>& cases,
                             const StudyOptions& options);

/// The usage checks of a study whose runs are exactly `cases`: ValidateCasesForFlags, then
/// RequireToleranceFlagsUsed and RequireBarrierGammaUsed. @throws std::invalid_argument as
/// they do.
void ValidateStudyCases(const std::vector<ClosedLoopCase>& cases, const StudyOptions& options);

/// A file-name-safe slug of a label: "T = 0.15, alpha = 20" -> "T0.15_alpha20", at most
/// kMaxFileNameSlugLength characters (FileNameSlug: a long label is cut, with a hash).
std::string Slug(const std::string& label);

/// Prints a fixed-width table of the cases (label, E over the window, mean |e|, max |y|,
/// diverged, peak |u|, peak |u'|) to stdout.
void PrintClosedLoopTable(const std::string& study, const std::vector<ClosedLoopCaseRun>& runs);

}  // namespace lookahead
