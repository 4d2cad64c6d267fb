#pragma once
/// @file
/// The result of one sweep point and its one-line text form, the form in which rows are
/// checkpointed and sent between MPI ranks. Numbers are written as the shortest decimal that
/// reads back exactly (FormatSweepNumber), so a row that went through a checkpoint or a
/// message is bit for bit the row computed, and the CSV is the same byte for byte.

#include <cstddef>
#include <string>
#include <vector>

namespace lookahead {

/// What happened at a point.
inline constexpr const char* kSweepOk = "ok";              ///< ran to the end
inline constexpr const char* kSweepDiverged = "diverged";  ///< the run diverged (values kept)
/// The run stopped early on an integrator's failure (values kept up to it).
inline constexpr const char* kSweepSolverFailure = "solver_failure";
/// The run stopped early on a singular dg/du (values kept up to it).
inline constexpr const char* kSweepSingularJacobian = "singular_jacobian";
inline constexpr const char* kSweepFailed = "failed";      ///< an error: no values, a reason
/// The evaluation was stopped by the installed interruption check (InterruptedError,
/// core/interruption.h): no values, the reason where it stopped.
inline constexpr const char* kSweepInterrupted = "interrupted";

/// True for a row whose run stopped early with its values kept up to the stop: kSweepDiverged,
/// kSweepSolverFailure, kSweepSingularJacobian (the names of RunStatus, RunStatusName).
bool SweepRowStoppedEarly(const std::string& status);

/// One point's row: status, the evaluator's values (one per column, NaN where none) and why
/// a point diverged or failed.
struct SweepRow {
  /// The point's index in the grid.
  std::size_t index = 0;
  /// kSweepOk, kSweepDiverged, kSweepSolverFailure, kSweepSingularJacobian, kSweepFailed or
  /// kSweepInterrupted.
  std::string status = kSweepOk;
  /// One value per column (NaN where none: all of them for a failed point).
  std::vector<double> values;
  std::string reason;  ///< empty for "ok"; one line (line breaks and tabs become spaces)
};

/// The longest reason kept (a longer one is cut and ends in "..."): rows stay small messages.
inline constexpr std::size_t kMaxSweepReasonLength = 1000;

/// "index\tstatus\tv1\t...\tvm\treason" without a line break; the reason is made one line
/// and cut to kMaxSweepReasonLength.
std::string EncodeSweepRow(const SweepRow& row);

/// The row of EncodeSweepRow's text with exactly value_count values.
/// @throws std::invalid_argument when the text is not such a row.
SweepRow DecodeSweepRow(const std::string& text, std::size_t value_count);

}  // namespace lookahead
