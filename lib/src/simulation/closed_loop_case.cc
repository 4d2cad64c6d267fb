#include "lookahead/simulation/closed_loop_case.h"

#include <chrono>
#include <cmath>
#include <vector>

#include "lookahead/core/validation.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_simulator.h"

namespace lookahead {

IntegratorConfig ClosedLoopCase::PaperLookaheadIntegratorConfig() {
  IntegratorConfig config;
  config.name = "euler";
  config.step_count = 100;
  return config;
}

ControllerConfig ControllerConfigOf(const ClosedLoopCase& spec) {
  ControllerConfig config;
  config.gain = spec.gain;
  config.preview = spec.preview;
  config.law = spec.law;
  config.newton = spec.newton;
  config.input_limits = spec.input_limits;
  return config;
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

PredictorConfig PredictorConfigOf(const ClosedLoopCase& spec) {
  PredictorConfig config;
  config.horizon = spec.T;
  config.lookahead = spec.lookahead;
  config.derivative_method = spec.sensitivity;
  return config;
}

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
  const InputLimits& limits = spec.input_limits;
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

}  // namespace

SimulationConfig SimulationConfigOf(const ClosedLoopCase& spec) {
  SimulationConfig simulation;
  simulation.t_final = spec.t_final;
  simulation.output_step = spec.output_step;
  simulation.loop = spec.loop;
  simulation.sample_period = spec.sample_period;
  simulation.measurement_noise = spec.measurement_noise;
  simulation.input_delay_samples = spec.input_delay_samples;
  simulation.allow_model_mismatch = spec.model != nullptr;
  return simulation;
}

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
    const auto& [a, b] = spec.error_window;
    if (!(std::isfinite(a) && std::isfinite(b) && 0.0 <= a && a < b && b <= spec.t_final)) {
      ThrowInvalidArgument(context, "error_window",
                           "[" + FormatNumber(a) + ", " + FormatNumber(b) + "]",
                           "inside [0, t_final = " + FormatNumber(spec.t_final) + "], a < b");
    }
  });
  CheckPart(ClosedLoopCasePart::kLoop, [&] { ValidateIntegratorConfig(spec.loop); });
  CheckPart(ClosedLoopCasePart::kLookahead, [&] { ValidateIntegratorConfig(spec.lookahead); });
  CheckPart(ClosedLoopCasePart::kPredictor,
            [&] { Predictor predictor(ModelOf(spec), PredictorConfigOf(spec)); });
  CheckPart(ClosedLoopCasePart::kSimulation,
            [&] { ResolveSimulationConfig(SimulationConfigOf(spec)); });
  CheckPart(ClosedLoopCasePart::kController, [&] {
    ValidateControllerConfig(ControllerConfigOf(spec), spec.plant->input_dimension());
    RequireInitialInputInBox(context, spec);
  });
}

ClosedLoopCaseRun RunClosedLoopCase(const ClosedLoopCase& spec) {
  ValidateClosedLoopCase(spec);
  const auto start = std::chrono::steady_clock::now();
  Predictor predictor(ModelOf(spec), PredictorConfigOf(spec));
  NewtonFlowController controller(predictor, *spec.reference, ControllerConfigOf(spec));
  const Vector x0 = spec.x0.size() ? spec.x0 : Vector::Zero(spec.plant->state_dimension());
  const Vector u0 = spec.u0.size() ? spec.u0 : Vector::Zero(spec.plant->input_dimension());
  ClosedLoopCaseRun run{spec, Simulate(*spec.plant, controller, *spec.reference, x0, u0,
                                       SimulationConfigOf(spec)),
                        {}, 0.0};
  run.metrics = ComputeMetrics(run.result, spec.error_window);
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

namespace {

nlohmann::json IntegratorJson(const IntegratorConfig& config) {
  nlohmann::json j;
  j["name"] = config.name;
  if (IsFixedStepIntegratorName(config.name)) {
    j["step_size"] = config.step_size ? nlohmann::json(*config.step_size) : nlohmann::json();
    j["step_count"] = config.step_count ? nlohmann::json(*config.step_count) : nlohmann::json();
  } else {
    j["rtol"] = config.rtol;
    j["atol"] = config.atol;
  }
  return j;
}

nlohmann::json StatisticsJson(const IntegratorStatistics& s) {
  return {{"calls", s.calls},
          {"steps", s.steps},
          {"rhs_evaluations", s.rhs_evaluations},
          {"sensitivity_rhs_evaluations", s.sensitivity_rhs_evaluations},
          {"jacobian_evaluations", s.jacobian_evaluations},
          {"rejected_steps", s.rejected_steps}};
}

}  // namespace

nlohmann::json ClosedLoopCaseToJson(const ClosedLoopCaseRun& run) {
  const ClosedLoopCase& c = run.spec;
  const TrackingMetrics& m = run.metrics;
  nlohmann::json params;
  params["plant"] = c.plant->name();
  params["reference"] = c.reference->Describe();
  params["T"] = c.T;
  params["alpha"] = c.gain.final_alpha();
  if (!c.gain.is_constant()) {
    params["alpha0"] = c.gain.initial_alpha();
    params["ramp_time"] = c.gain.ramp_time();
  }
  params["preview"] = ReferencePreviewName(c.preview);
  params["law"] = ControlLawName(c.law);
  params["newton"] = NewtonStepMethodName(c.newton.method);
  params["newton_damping"] = c.newton.method == NewtonStepConfig::Method::kDamped
                                 ? nlohmann::json(c.newton.damping_or_default())
                                 : nlohmann::json();
  params["newton_cutoff"] = c.newton.method == NewtonStepConfig::Method::kPseudoInverse
                                ? nlohmann::json(c.newton.cutoff_or_default())
                                : nlohmann::json();
  params["input_limits"] = DescribeInputLimits(c.input_limits);
  params["barrier_gamma"] =
      c.input_limits.active() ? nlohmann::json(c.input_limits.gamma) : nlohmann::json();
  params["loop_integrator"] = c.loop.name;
  // What ran (Simulate's resolved settings), not only what was asked.
  params["dt"] =
      c.sample_period ? nlohmann::json(*c.sample_period) : NumberOrNull(run.result.loop_step_size);
  params["sampled_data"] = c.sample_period.has_value();
  params["lookahead_integrator"] = c.lookahead.name;
  params["lookahead_steps"] = IsFixedStepIntegratorName(c.lookahead.name) && !c.lookahead.step_size
                                  ? nlohmann::json(c.lookahead.step_count.value_or(100))
                                  : nlohmann::json();
  params["sensitivity_method"] = c.sensitivity;
  params["loop"] = IntegratorJson(c.loop);
  params["lookahead"] = IntegratorJson(c.lookahead);
  params["t_final"] = c.t_final;
  params["output_step"] = run.result.output_step;
  params["x0"] = VectorToJson(c.x0.size() ? c.x0 : Vector::Zero(c.plant->state_dimension()));
  params["u0"] = VectorToJson(c.u0.size() ? c.u0 : Vector::Zero(c.plant->input_dimension()));
  if (c.model) params["model"] = c.model->name();
  if (c.measurement_noise.enabled()) {
    params["measurement_noise"] = {{"standard_deviation", c.measurement_noise.standard_deviation},
                                   {"seed", c.measurement_noise.seed}};
  }
  if (c.input_delay_samples != 0) params["input_delay_samples"] = c.input_delay_samples;

  nlohmann::json metrics;
  metrics["error_integral"] = NumberOrNull(m.error_integral);
  metrics["error_window"] = {m.error_window[0], m.error_window[1]};
  metrics["mean_abs_error"] = NumberOrNull(m.mean_abs_error);
  metrics["max_abs_output"] = NumberOrNull(m.max_abs_output);
  metrics["final_output"] = VectorToJson(m.final_output);
  metrics["final_state"] = VectorToJson(m.final_state);
  metrics["diverged"] = m.diverged;
  metrics["divergence_time"] = NumberOrNull(m.divergence_time);
  metrics["divergence_reason"] = run.result.divergence_reason;
  metrics["status"] = RunStatusName(run.result.status);
  metrics["peak_abs_input"] = NumberOrNull(m.peak_abs_input);
  metrics["peak_abs_input_rate"] = NumberOrNull(m.peak_abs_input_rate);
  metrics["input_limit_violation"] =
      NumberOrNull(MaxLimitViolation(c.input_limits, run.result.states, run.result.inputs));
  metrics["min_reciprocal_condition"] = NumberOrNull(m.min_reciprocal_condition);

  return {{"label", c.label},
          {"params", params},
          {"metrics", metrics},
          {"statistics",
           {{"loop", StatisticsJson(run.result.loop)},
            {"lookahead", StatisticsJson(run.result.lookahead)},
            {"wall_seconds", run.wall_seconds}}}};
}

void WriteClosedLoopCaseCsv(const ClosedLoopCaseRun& run, const std::filesystem::path& path) {
  const SimulationResult& r = run.result;
  std::vector<std::string> header{"t"};
  auto add = [&](const std::string& stem, Eigen::Index count) {
    for (Eigen::Index i = 0; i < count; ++i) header.push_back(stem + std::to_string(i + 1));
  };
  add("x", r.states.cols());
  add("u", r.inputs.cols());
  add("y", r.outputs.cols());
  add("r", r.references.cols());
  header.push_back("error");
  add("udot", r.input_rates.cols());
  CsvTable table(header);
  for (std::size_t i = 0; i < r.sample_count(); ++i) {
    const Eigen::Index row = static_cast<Eigen::Index>(i);
    std::vector<double> values{r.time[i]};
    auto append = [&](const Matrix& m) {
      for (Eigen::Index j = 0; j < m.cols(); ++j) values.push_back(m(row, j));
    };
    append(r.states);
    append(r.inputs);
    append(r.outputs);
    append(r.references);
    values.push_back((r.references.row(row) - r.outputs.row(row)).norm());
    append(r.input_rates);
    table.AddRow(values);
  }
  table.WriteCsv(path);
}

}  // namespace lookahead
