#pragma once
/// @file
/// A case file over a sweep grid (target lookahead::sweep_cases, with lookahead::cases): each
/// point's values are written into the file's TOML table before the loader reads it, so any
/// key of the file can be swept and every value is checked by the loader exactly as if it had
/// been written in the file. Fields:
///   a key of the file, dotted: `controller.T`, `controller.alpha`, `loop.step_size`,
///     `lookahead.step_count`, `lookahead.rtol`, `plant.a`, `simulation.t_final`, ...;
///     an element of an array by its 0-based index: `simulation.x0[1]` is x0's second entry;
///     `loop.integrator` and `lookahead.integrator` are the tables' `name` (integrator names);
///   `model.<plant key>`: the controller's model gets that plant parameter while the simulated
///     plant keeps the file's (model mismatch, ClosedLoopCase::model);
///   `noise.standard_deviation`, `noise.seed`: measurement noise on the sampled state, and
///   `delay.samples`: an input delay in sample periods (both need simulation.sample_period).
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
  ///   shared flags, ApplyCaseOverrides); a grid field must not set what they set.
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
  /// @throws std::invalid_argument "Invalid grid field <field>: <value>: <why>", or "Invalid
  ///   grid point lookahead.integrator=rk4: rtol = 1e-06: every integrator of this run is
  ///   fixed-step ...".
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
