#pragma once
/// @file
/// A tracking case: plant, reference, controller and simulation settings in, the run and its
/// metrics out (one row of the paper's experiment tables, or a user's own case). Its
/// summary.json and CSV shapes are in the reporting layer (reporting/closed_loop_case_report.h).

#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/reference.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/measurement_noise.h"
#include "lookahead/simulation/metrics.h"
#include "lookahead/simulation/simulation_config.h"
#include "lookahead/simulation/simulation_result.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// The paper's predictor (its Section III): horizon T = 1, the Euler lookahead with 100 steps
/// (ClosedLoopCase::PaperLookaheadIntegratorConfig), derivative_method "integrator" (exact discrete
/// sensitivities), finite_difference_step unset.
PredictorConfig PaperPredictorConfig();

/// The paper's run: t_initial 0, t_final 10, output_step 0.01, the Euler loop with dt = 0.01
/// (PaperLoopIntegratorConfig), plain (not sampled-data) mode, no loop imperfections.
SimulationConfig PaperSimulationConfig();

/// Everything that defines a closed-loop case: plant, reference and model, and the library's
/// three settings structs as they are, the predictor's, the controller's and the run's
/// (RunClosedLoopCase builds the Predictor, the NewtonFlowController and the Simulate call from
/// them directly). Defaults are the paper's (its Section III): Euler loop dt = 0.01, Euler
/// lookahead with 100 steps, exact discrete sensitivities, T = 1, alpha = 1, preview t+T,
/// t_final 10, output_step 0.01, x0 = 0, u0 = 0.
///
/// Every field is honoured exactly as set, or refused by ValidateClosedLoopCase (never silently
/// replaced):
/// - predictor: all fields honoured (horizon is the case's T; finite_difference_step is read by
///   derivative_method "finite-difference" and refused by the Predictor with another method);
/// - controller: all fields honoured (min_reciprocal_condition included);
/// - simulation: honoured, except t_initial, which must be 0 (the case runs from 0: the error
///   window, the summary and every front-end assume it; another value is refused), and
///   allow_model_mismatch, which the case derives from `model` (a model set is model mismatch
///   allowed) and which must therefore stay false (true is refused: set `model` instead).
struct ClosedLoopCase {
  std::string label;                            ///< e.g. "T = 0.15, alpha = 20"
  std::shared_ptr<const Plant> plant;           ///< required
  std::shared_ptr<const Reference> reference;   ///< required, dimension k
  /// The controller's model, predicted by the lookahead; empty: `plant` itself. A model other
  /// than `plant` is model mismatch: `plant` is simulated, `model` predicted (same dimensions).
  /// Off by default; the run is then bit for bit the one without it.
  std::shared_ptr<const Plant> model;
  /// The lookahead: horizon (T), lookahead integrator, derivative_method of dg/du
  /// ("integrator", "finite-difference" or "analytic": case file controller.derivative_method,
  /// flag --sensitivity, summary derivative_method) and finite_difference_step.
  PredictorConfig predictor = PaperPredictorConfig();
  /// The flow: gain (alpha, constant 1 by default), preview (r(t + T) by default, or r(t)),
  /// law, newton step, input_limits (barrier-kept, default none), min_reciprocal_condition.
  ControllerConfig controller;
  /// The run: t_final (> 0; the run starts at t_initial = 0), output_step (the recording step,
  /// > 0), loop (the loop integrator), sample_period (sampled-data mode), divergence_bound,
  /// and the robustness imperfections measurement_noise and input_delay_samples (sampled-data
  /// mode only, all off by default: the run is then bit for bit the one without them).
  /// allow_model_mismatch is derived from `model` (see above).
  SimulationConfig simulation = PaperSimulationConfig();
  Vector x0;                                    ///< empty: zero of size n
  Vector u0;                                    ///< empty: zero of size k
  /// The window [a, b] of the tracking metrics (error_integral, ...); empty: [0, t_final].
  /// Read it through ErrorWindowOf, never directly.
  std::optional<std::array<double, 2>> error_window;

  /// The paper's lookahead: forward Euler with 100 steps (step 0.01 T).
  static IntegratorConfig PaperLookaheadIntegratorConfig();
};

/// The window the metrics of spec are computed over: spec.error_window when set, otherwise
/// [0, spec.simulation.t_final] (the one default of every front-end: case file, flags, Python).
std::array<double, 2> ErrorWindowOf(const ClosedLoopCase& spec);

/// The settings Simulate runs the case with: spec.simulation with allow_model_mismatch =
/// (spec.model != nullptr).
SimulationConfig SimulationConfigOf(const ClosedLoopCase& spec);

/// A case after it ran.
struct ClosedLoopCaseRun {
  /// The case as it was run.
  ClosedLoopCase spec;
  /// The recorded run.
  SimulationResult result;
  /// Its metrics over ErrorWindowOf(spec).
  TrackingMetrics metrics;
  /// Wall time of the run, s.
  double wall_seconds = 0.0;
};

/// The parts of a case ValidateClosedLoopCase checks, in order; a failure's message starts
/// with the part's name and ": ".
enum class ClosedLoopCasePart { kCase, kLoop, kLookahead, kPredictor, kSimulation, kController };

/// "case", "loop", "lookahead", "predictor", "simulation", "controller".
std::string ClosedLoopCasePartName(ClosedLoopCasePart part);

/// std::invalid_argument from ValidateClosedLoopCase: which part was wrong, and the message.
class InvalidClosedLoopCase : public std::invalid_argument {
 public:
  /// The error of part; what() is the part's name, ": " and message.
  InvalidClosedLoopCase(ClosedLoopCasePart part, const std::string& message);
  /// The part that was wrong.
  ClosedLoopCasePart part() const { return part_; }

 private:
  ClosedLoopCasePart part_;
};

/// Checks everything RunClosedLoopCase would refuse, without running: plant and reference
/// set, a model of the plant's dimensions, ErrorWindowOf(spec) inside [0, t_final], the loop
/// IntegratorConfig (simulation.loop), the lookahead IntegratorConfig (predictor.lookahead), the
/// predictor (horizon, derivative method on this plant, by building it), the simulation
/// (t_initial = 0, allow_model_mismatch false, then the resolved SimulationConfigOf(spec): loop
/// step against the recording step, sizes), and the controller (ValidateControllerConfig:
/// min_reciprocal_condition, Newton step settings, input limits against k; u0 inside the limits).
/// @throws InvalidClosedLoopCase naming the part, the field and its value.
void ValidateClosedLoopCase(const ClosedLoopCase& spec);

/// Builds the Predictor from spec.predictor (on spec.model, else spec.plant), the
/// NewtonFlowController from spec.controller, simulates spec.plant with SimulationConfigOf(spec)
/// and computes the metrics over ErrorWindowOf(spec).
/// @throws InvalidClosedLoopCase (a std::invalid_argument) on a bad case, before running.
ClosedLoopCaseRun RunClosedLoopCase(const ClosedLoopCase& spec);

/// "euler dt=0.01" / "rk4 100 steps" / "cvodes-bdf rtol=1e-08 atol=1e-10".
std::string DescribeIntegrator(const IntegratorConfig& config);

}  // namespace lookahead
