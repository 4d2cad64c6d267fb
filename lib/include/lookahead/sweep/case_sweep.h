#pragma once
/// @file
/// A case file over a sweep grid (target lookahead::sweep_cases, with lookahead::cases). Fields:
///   a setting of the closed-loop case by its sweep key in the settings schema
///     (case_settings.h: `controller.T`, `controller.alpha`, `controller.law`,
///     `loop.step_size`, `lookahead.step_count`, `lookahead.rtol`, `simulation.t_final`,
///     `noise.standard_deviation`, `noise.seed`, `delay.samples`, ...; `loop.integrator` and
///     `lookahead.integrator` are kept aliases of `loop.name` and `lookahead.name`): the value
///     is parsed and checked by the schema (ParseSettingText: "Invalid grid point
///     controller.alpha=-1: controller.alpha = -1: must be a number > 0") and given over the
///     file's settings with the overrides (ApplyCaseOverrides, so a key of the file the point
///     leaves unread is refused at its position; noise and delay need simulation.sample_period);
///   any other key of the file, dotted (`plant.a`, `reference.omega`,
///     `controller.alpha_schedule.final`, an entry of an array by its 0-based index:
///     `simulation.x0[1]` is x0's second entry): written into the file's TOML table before the
///     loader reads it, checked by the loader exactly as if it had been written in the file;
///   `model.<plant key>`: the controller's model gets that plant parameter while the simulated
///     plant keeps the file's (model mismatch, ClosedLoopCase::model).
/// What a point yields: the tracking metrics (kMetrics), or the horizons T* of the continuous
/// loop and of the case's simulated loop at the equilibrium of its target (kBoundary,
/// FindCaseBoundaries over [analysis] T_range, without confirming simulations).

#include <string>
#include <vector>

#include "lookahead/cases/case_file.h"
#include "lookahead/simulation/closed_loop_case_overrides.h"
#include "lookahead/sweep/sweep_grid.h"
#include "lookahead/sweep/sweep_row.h"

namespace lookahead {

/// What each point of a case sweep computes (`--what metrics|boundary`).
enum class CaseSweepWhat { kMetrics, kBoundary };

/// "metrics" / "boundary". @throws std::invalid_argument for another name (ParseCaseSweepWhat).
CaseSweepWhat ParseCaseSweepWhat(const std::string& name);
/// "metrics" or "boundary", the name ParseCaseSweepWhat reads.
std::string CaseSweepWhatName(CaseSweepWhat what);

/// Crossings reported per loop in a boundary sweep (the first ones in T).
inline constexpr int kCaseSweepCrossings = 3;

/// A case file and what to compute at each point. Thread-safe: Evaluate may run on several
/// threads at once (each call parses and builds its own case).
class CaseSweep {
 public:
  /// @param file a loaded case file (LoadCaseFile); its text is what the points modify.
  /// @param overrides applied to every point's case after the file is read (the programs'
  ///   shared flags, the controller variants' among them: ApplyCaseOverrides); a grid field
  ///   must not set what they set (CheckGrid refuses it).
  /// @throws std::invalid_argument when the case has no plant with state (a memoryless plant:
  ///   sweeps run the closed loop); CaseFileError at [reference] for kBoundary on a case
  ///   without a constant target (CaseEquilibriumTarget, as the boundary program).
  /// @param what the row each point computes: the run's metrics or the stability boundaries.
  CaseSweep(CaseFile file, CaseSweepWhat what, CaseOverrides overrides = {});

  /// The values of a row, in order: kMetrics error_integral, mean_abs_error, final_abs_error,
  /// max_abs_output, peak_abs_input, peak_abs_input_rate, divergence_time, lookahead_steps
  /// (on a diverged row error_integral and mean_abs_error are over the error window up to
  /// the last sample, ComputeMetricsUpToDivergence);
  /// kBoundary continuous_crossings, continuous_tstar_1..3, loop_crossings, loop_tstar_1..3.
  const std::vector<std::string>& columns() const { return columns_; }
  /// What each point computes.
  CaseSweepWhat what() const { return what_; }
  /// The case file the points modify.
  const CaseFile& file() const { return file_; }

  /// Refuses a grid any of whose values the case cannot take, before anything runs: every
  /// value of every axis (the other axes at their first value; at most 1000 values per axis,
  /// beyond that the first and the last) is applied and the case checked
  /// (ValidateClosedLoopCase). With an rtol or atol override, every distinct choice of the
  /// axes that choose integrators (loop.name / loop.integrator, lookahead.name /
  /// lookahead.integrator, controller.derivative_method) must run an integrator that reads it
  /// (RequireToleranceOverridesRead): a point whose integrators are all fixed-step is refused
  /// rather than run with the tolerance dropped.
  /// A grid field that sets a setting the overrides set (or one it excludes: --alpha and
  /// controller.alpha_schedule.final) is refused first.
  /// @throws std::invalid_argument "Invalid grid field <field>: <value>: <why>", "Invalid grid
  ///   point controller.alpha=-1: controller.alpha = -1: must be a number > 0", "Invalid grid
  ///   point lookahead.integrator=rk4: --rtol: rtol = 1e-06: not read by this case ...", or
  ///   "Invalid command line: --alpha and --grid controller.alpha set the same setting; give
  ///   one".
  void CheckGrid(const SweepGrid& grid) const;

  /// The case at a point. @throws std::invalid_argument naming the field when a value cannot
  ///   be applied or the loader refuses it.
  ClosedLoopCase CaseAt(const SweepPoint& point) const;

  /// The point's row: "ok", or "diverged" with its reason (the metrics up to the divergence);
  /// an exception becomes a "failed" row in EvaluateSweepPoint.
  SweepRow Evaluate(const SweepPoint& point) const;

 private:
  CaseFile file_;
  CaseSweepWhat what_;
  CaseOverrides overrides_;
  std::vector<std::string> columns_;
};

}  // namespace lookahead
