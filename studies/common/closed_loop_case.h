#pragma once
/// @file
/// The study side of a closed-loop case (lookahead/simulation/closed_loop_case.h): the shared
/// flags applied to it, file-name slugs and the stdout table.

#include <string>
#include <vector>

#include "common/study_options.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// Applies the settings flags to a paper case, in schema order (ApplyCaseOverrides): --T,
/// --alpha (a constant alpha replaces the case's schedule), the integrators, --dt (loop step,
/// or sample period in sampled-data mode), the controller variants, ...
ClosedLoopCase ApplyStudyOptions(ClosedLoopCase paper_case, const StudyOptions& options);

/// Checks every case (ValidateClosedLoopCase) before anything runs or is written; a bad one
/// is reported naming the settings flags the user gave:
/// "Invalid command line: --sensitivity analytic (case T = 2): predictor: Invalid ...".
/// @throws std::invalid_argument (a usage error, exit status 2, in RunStudy's validate step).
void ValidateCasesForFlags(const std::vector<ClosedLoopCase>& cases, const StudyOptions& options);

/// The usage checks of a study whose runs are exactly `cases`: the schema's rule that a setting
/// no case of the run reads is refused (RequireSettingsReadByRun over the settings flags, e.g.
/// --rtol on fixed-step integrators, --barrier-gamma without input limits), then
/// ValidateCasesForFlags. @throws std::invalid_argument "Invalid command line: ..." (a usage error).
void ValidateStudyCases(const std::vector<ClosedLoopCase>& cases, const StudyOptions& options);

/// A file-name-safe slug of a label: "T = 0.15, alpha = 20" -> "T0.15_alpha20", at most
/// kMaxFileNameSlugLength characters (FileNameSlug: a long label is cut, with a hash).
std::string Slug(const std::string& label);

/// Prints a fixed-width table of the cases (label, E over the window, mean |e|, max |y|,
/// diverged, peak |u|, peak |u'|) to stdout.
void PrintClosedLoopTable(const std::string& study, const std::vector<ClosedLoopCaseRun>& runs);

}  // namespace lookahead
