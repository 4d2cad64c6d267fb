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
#include "lookahead/simulation/measurement_noise.h"
#include "lookahead/simulation/metrics.h"
#include "lookahead/simulation/simulation_config.h"
#include "lookahead/simulation/simulation_result.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// Everything that defines a closed-loop case. Defaults are the paper's (its Section III):
/// Euler loop dt = 0.01, Euler lookahead with 100 steps, exact discrete sensitivities,
/// alpha = 1, preview t+T, x0 = 0, u0 = 0.
struct ClosedLoopCase {
  std::string label;                            ///< e.g. "T = 0.15, alpha = 20"
  std::shared_ptr<const Plant> plant;           ///< required
  std::shared_ptr<const Reference> reference;   ///< required, dimension k
  double T = 1.0;                               ///< lookahead horizon
  GainSchedule gain;                            ///< alpha (constant 1 by default)
  /// Which reference value g(u) is matched to: r(t + T) (default) or r(t).
  ControllerConfig::ReferencePreview preview = ControllerConfig::ReferencePreview::kAhead;
  ControlLaw law = ControlLaw::kPaper;          ///< the flow law (ControllerConfig::law)
  NewtonStepConfig newton;                      ///< the Newton step (ControllerConfig::newton)
  InputLimits input_limits;                     ///< barrier-kept limits (default none)
  IntegratorConfig loop = PaperLoopIntegratorConfig();  ///< euler, step_size 0.01
  /// The lookahead integrator (default the paper's: euler, 100 steps).
  IntegratorConfig lookahead = PaperLookaheadIntegratorConfig();
  /// The derivative method of dg/du: "integrator" (default), "finite-difference" or "analytic"
  /// (case file controller.derivative_method, flag --sensitivity, summary derivative_method).
  std::string derivative_method = "integrator";
  Vector x0;                                    ///< empty: zero of size n
  Vector u0;                                    ///< empty: zero of size k
  /// The run's end, s, > 0 (the run starts at 0).
  double t_final = 10.0;
  /// The recording step, s, > 0.
  double output_step = 0.01;
  std::optional<double> sample_period;          ///< sampled-data mode
  /// The window [a, b] of the tracking metrics (error_integral, ...); empty: [0, t_final].
  /// Read it through ErrorWindowOf, never directly.
  std::optional<std::array<double, 2>> error_window;

  // Robustness (all off by default; the run is then bit for bit the one without them).
  /// The controller's model, predicted by the lookahead; empty: `plant` itself. A model other
  /// than `plant` is model mismatch: `plant` is simulated, `model` predicted (same dimensions).
  std::shared_ptr<const Plant> model;
  /// Noise on the state the controller samples (sampled-data mode only, see SimulationConfig).
  MeasurementNoise measurement_noise;
  /// Input delay in sample periods (sampled-data mode only, see SimulationConfig).
  int input_delay_samples = 0;

  /// The paper's lookahead: forward Euler with 100 steps (step 0.01 T).
  static IntegratorConfig PaperLookaheadIntegratorConfig();
};

/// The window the metrics of spec are computed over: spec.error_window when set, otherwise
/// [0, spec.t_final] (the one default of every front-end: case file, flags, Python).
std::array<double, 2> ErrorWindowOf(const ClosedLoopCase& spec);

/// The controller settings of a case: gain, preview, law, Newton step and input limits.
ControllerConfig ControllerConfigOf(const ClosedLoopCase& spec);

/// The loop settings of a case: t_final, output_step, loop, sample_period, measurement noise,
/// input delay, and allow_model_mismatch when it has a model.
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
/// set, a model of the plant's dimensions, the loop IntegratorConfig, the lookahead IntegratorConfig, the predictor (horizon,
/// derivative method on this plant, by building it), the resolved SimulationConfig (loop step
/// against the recording step, sizes), ErrorWindowOf(spec) inside [0, t_final], and the controller's
/// variants (ValidateControllerConfig: Newton step settings, input limits against k).
/// @throws InvalidClosedLoopCase naming the part, the field and its value.
void ValidateClosedLoopCase(const ClosedLoopCase& spec);

/// Builds predictor and controller, simulates and computes the metrics over ErrorWindowOf(spec).
/// @throws InvalidClosedLoopCase (a std::invalid_argument) on a bad case, before running.
ClosedLoopCaseRun RunClosedLoopCase(const ClosedLoopCase& spec);

/// "euler dt=0.01" / "rk4 100 steps" / "cvodes-bdf rtol=1e-08 atol=1e-10".
std::string DescribeIntegrator(const IntegratorConfig& config);

}  // namespace lookahead
