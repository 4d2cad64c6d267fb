#include "lookahead/simulation/closed_loop_case.h"

#include <chrono>
#include <cmath>
#include <vector>

#include "lookahead/core/validation.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_simulator.h"

namespace lookahead {

IntegratorConfig ClosedLoopCase::PaperLookaheadIntegratorConfig() {
  IntegratorConfig config;
  config.name = "euler";
  config.step_count = 100;
  return config;
}

PredictorConfig PaperPredictorConfig() {
  PredictorConfig config;
  config.horizon = 1.0;
  config.lookahead = ClosedLoopCase::PaperLookaheadIntegratorConfig();
  config.derivative_method = "integrator";
  return config;
}

SimulationConfig PaperSimulationConfig() {
  SimulationConfig config;
  config.t_initial = 0.0;
  config.t_final = 10.0;
  config.output_step = 0.01;
  config.loop = PaperLoopIntegratorConfig();
  return config;
}

std::array<double, 2> ErrorWindowOf(const ClosedLoopCase& spec) {
  return spec.error_window.value_or(std::array<double, 2>{0.0, spec.simulation.t_final});
}

SimulationConfig SimulationConfigOf(const ClosedLoopCase& spec) {
  SimulationConfig simulation = spec.simulation;
  simulation.allow_model_mismatch = spec.model != nullptr;
  return simulation;
}

std::string ClosedLoopCasePartName(ClosedLoopCasePart part) {
  switch (part) {
    case ClosedLoopCasePart::kCase: return "case";
    case ClosedLoopCasePart::kLoop: return "loop";
    case ClosedLoopCasePart::kLookahead: return "lookahead";
    case ClosedLoopCasePart::kPredictor: return "predictor";
    case ClosedLoopCasePart::kSimulation: return "simulation";
    case ClosedLoopCasePart::kController: return "controller";
  }
  return "case";
}

InvalidClosedLoopCase::InvalidClosedLoopCase(ClosedLoopCasePart part, const std::string& message)
    : std::invalid_argument(ClosedLoopCasePartName(part) + ": " + message), part_(part) {}

namespace {

// The plant the controller predicts with.
const Plant& ModelOf(const ClosedLoopCase& spec) {
  return spec.model ? *spec.model : *spec.plant;
}

// Runs check(); a std::invalid_argument from it becomes InvalidClosedLoopCase(part).
template <typename Check>
void CheckPart(ClosedLoopCasePart part, Check&& check) {
  try {
    check();
  } catch (const InvalidClosedLoopCase&) {
    throw;
  } catch (const std::invalid_argument& error) {
    throw InvalidClosedLoopCase(part, error.what());
  }
}

// The barrier keeps u inside the box only from a start inside it: a u0 outside would stay
// outside (the filter slows the approach to a bound, it does not pull u back).
void RequireInitialInputInBox(const std::string& context, const ClosedLoopCase& spec) {
  const InputLimits& limits = spec.controller.input_limits;
  if (!limits.has_box()) return;
  const Vector u0 = spec.u0.size() ? spec.u0 : Vector::Zero(spec.plant->input_dimension());
  for (Eigen::Index i = 0; i < u0.size() && i < limits.lower.size(); ++i) {
    if (!(limits.lower(i) <= u0(i) && u0(i) <= limits.upper(i))) {
      ThrowInvalidArgument(context, "u0[" + std::to_string(i) + "]",
                           FormatNumber(u0(i)) + (spec.u0.size() ? "" : " (the default u0 = 0)"),
                           "inside the input limits [" + FormatNumber(limits.lower(i)) + ", " +
                               FormatNumber(limits.upper(i)) + "]");
    }
  }
}

// The two SimulationConfig fields a case does not take as set: the run starts at 0 (the error
// window, the summary and the front-ends assume it), and model mismatch follows `model`.
void RequireCaseSimulationFields(const std::string& context, const SimulationConfig& simulation) {
  if (simulation.t_initial != 0.0) {
    ThrowInvalidArgument(context, "simulation.t_initial", FormatNumber(simulation.t_initial),
                         "0 (a case runs from t = 0)");
  }
  if (simulation.allow_model_mismatch) {
    ThrowInvalidArgument(context, "simulation.allow_model_mismatch", "true",
                         "false (a case derives it from model: set model instead)");
  }
}

}  // namespace

void ValidateClosedLoopCase(const ClosedLoopCase& spec) {
  const std::string context = "ClosedLoopCase " + spec.label;
  CheckPart(ClosedLoopCasePart::kCase, [&] {
    if (!spec.plant) ThrowInvalidArgument(context, "plant", "null", "set");
    if (!spec.reference) ThrowInvalidArgument(context, "reference", "null", "set");
    if (spec.model) {
      RequireDimension(context, "model state dimension", spec.model->state_dimension(),
                       spec.plant->state_dimension());
      RequireDimension(context, "model input dimension", spec.model->input_dimension(),
                       spec.plant->input_dimension());
    }
    const auto [a, b] = ErrorWindowOf(spec);
    const double t_final = spec.simulation.t_final;
    if (!(std::isfinite(a) && std::isfinite(b) && 0.0 <= a && a < b && b <= t_final)) {
      ThrowInvalidArgument(context, "error_window",
                           "[" + FormatNumber(a) + ", " + FormatNumber(b) + "]",
                           "inside [0, t_final = " + FormatNumber(t_final) + "], a < b");
    }
  });
  CheckPart(ClosedLoopCasePart::kLoop, [&] { ValidateIntegratorConfig(spec.simulation.loop); });
  CheckPart(ClosedLoopCasePart::kLookahead,
            [&] { ValidateIntegratorConfig(spec.predictor.lookahead); });
  CheckPart(ClosedLoopCasePart::kPredictor,
            [&] { Predictor predictor(ModelOf(spec), spec.predictor); });
  CheckPart(ClosedLoopCasePart::kSimulation, [&] {
    RequireCaseSimulationFields(context, spec.simulation);
    ResolveSimulationConfig(SimulationConfigOf(spec));
  });
  CheckPart(ClosedLoopCasePart::kController, [&] {
    ValidateControllerConfig(spec.controller, spec.plant->input_dimension());
    RequireInitialInputInBox(context, spec);
  });
}

ClosedLoopCaseRun RunClosedLoopCase(const ClosedLoopCase& spec) {
  ValidateClosedLoopCase(spec);
  const auto start = std::chrono::steady_clock::now();
  Predictor predictor(ModelOf(spec), spec.predictor);
  NewtonFlowController controller(predictor, *spec.reference, spec.controller);
  const Vector x0 = spec.x0.size() ? spec.x0 : Vector::Zero(spec.plant->state_dimension());
  const Vector u0 = spec.u0.size() ? spec.u0 : Vector::Zero(spec.plant->input_dimension());
  ClosedLoopCaseRun run{spec, Simulate(*spec.plant, controller, *spec.reference, x0, u0,
                                       SimulationConfigOf(spec)),
                        {}, 0.0};
  run.metrics = ComputeMetrics(run.result, ErrorWindowOf(spec));
  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

std::string DescribeIntegrator(const IntegratorConfig& config) {
  if (IsFixedStepIntegratorName(config.name)) {
    if (config.step_size) return config.name + " dt=" + FormatNumber(*config.step_size);
    return config.name + " " + std::to_string(config.step_count.value_or(100)) + " steps";
  }
  return config.name + " rtol=" + FormatNumber(config.rtol) + " atol=" + FormatNumber(config.atol);
}

}  // namespace lookahead
