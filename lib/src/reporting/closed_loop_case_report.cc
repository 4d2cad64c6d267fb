#include "lookahead/reporting/closed_loop_case_report.h"

#include <cstdlib>

#include <string>
#include <vector>

#include "lookahead/core/validation.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/json_summary.h"

namespace lookahead {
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
    j["max_steps"] = config.max_steps;
    j["sensitivity_error_control"] = config.sensitivity_error_control;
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
  params["T"] = c.predictor.horizon;
  params["alpha"] = c.controller.gain.final_alpha();
  if (!c.controller.gain.is_constant()) {
    params["alpha0"] = c.controller.gain.initial_alpha();
    params["ramp_time"] = c.controller.gain.ramp_time();
  }
  params["preview"] = ReferencePreviewName(c.controller.preview);
  params["law"] = ControlLawName(c.controller.law);
  params["newton"] = NewtonStepMethodName(c.controller.newton.method);
  params["newton_damping"] = c.controller.newton.method == NewtonStepConfig::Method::kDamped
                                 ? nlohmann::json(c.controller.newton.damping_or_default())
                                 : nlohmann::json();
  params["newton_cutoff"] = c.controller.newton.method == NewtonStepConfig::Method::kPseudoInverse
                                ? nlohmann::json(c.controller.newton.cutoff_or_default())
                                : nlohmann::json();
  params["input_limits"] = DescribeInputLimits(c.controller.input_limits);
  params["barrier_gamma"] = c.controller.input_limits.active()
                                ? nlohmann::json(c.controller.input_limits.gamma)
                                : nlohmann::json();
  params["loop_integrator"] = c.simulation.loop.name;
  // What ran (Simulate's resolved settings), not only what was asked.
  params["dt"] = c.simulation.sample_period ? nlohmann::json(*c.simulation.sample_period)
                                            : NumberOrNull(run.result.loop_step_size);
  params["sampled_data"] = c.simulation.sample_period.has_value();
  params["lookahead_integrator"] = c.predictor.lookahead.name;
  params["lookahead_steps"] =
      IsFixedStepIntegratorName(c.predictor.lookahead.name) && !c.predictor.lookahead.step_size
          ? nlohmann::json(c.predictor.lookahead.step_count.value_or(100))
          : nlohmann::json();
  params["derivative_method"] = c.predictor.derivative_method;
  params["loop"] = IntegratorJson(c.simulation.loop);
  params["lookahead"] = IntegratorJson(c.predictor.lookahead);
  params["t_final"] = c.simulation.t_final;
  params["output_step"] = run.result.output_step;
  params["x0"] = VectorToJson(c.x0.size() ? c.x0 : Vector::Zero(c.plant->state_dimension()));
  params["u0"] = VectorToJson(c.u0.size() ? c.u0 : Vector::Zero(c.plant->input_dimension()));
  if (c.model) params["model"] = c.model->name();
  if (c.simulation.measurement_noise.enabled()) {
    params["measurement_noise"] = {
        {"standard_deviation", c.simulation.measurement_noise.standard_deviation},
        {"seed", c.simulation.measurement_noise.seed}};
  }
  if (c.simulation.input_delay_samples != 0)
    params["input_delay_samples"] = c.simulation.input_delay_samples;
  // Settings of the composed structs that no front-end sets: recorded when not the default.
  if (c.predictor.finite_difference_step)
    params["finite_difference_step"] = *c.predictor.finite_difference_step;
  if (c.controller.min_reciprocal_condition != ControllerConfig{}.min_reciprocal_condition)
    params["min_reciprocal_condition"] = c.controller.min_reciprocal_condition;
  if (c.simulation.divergence_bound != SimulationConfig{}.divergence_bound)
    params["divergence_bound"] = c.simulation.divergence_bound;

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
  metrics["input_limit_violation"] = NumberOrNull(
      MaxLimitViolation(c.controller.input_limits, run.result.states, run.result.inputs));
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

nlohmann::json CaseOverridesToJson(const CaseOverrides& overrides) {
  nlohmann::json json = nlohmann::json::object();
  for (const GivenSetting& g : overrides.given()) {
    json[g.setting->name] = SettingValueToJson(*g.setting, g.value);
  }
  return json;
}

nlohmann::json SettingValueToJson(const CaseSetting& setting, const SettingValue& value) {
  switch (setting.type) {
    case SettingType::kReal: return value.number;
    case SettingType::kInteger:
      if (setting.minimum >= 0.0) return std::strtoull(value.text.c_str(), nullptr, 10);
      return static_cast<long long>(value.number);
    case SettingType::kBoolean: return value.number != 0.0;
    case SettingType::kName:
    case SettingType::kText: return value.text;
    case SettingType::kVector:
    case SettingType::kTable: return value.numbers;
  }
  return nullptr;
}

std::string MarkOverriddenLabel(const std::string& label, const nlohmann::json& given) {
  if (given.empty()) return label;
  std::string settings;
  for (const auto& [key, value] : given.items()) {
    if (!settings.empty()) settings += ", ";
    settings += key + " = " + (value.is_string()         ? value.get<std::string>()
                               : value.is_number_float() ? FormatNumber(value.get<double>())
                                                         : value.dump());
  }
  return label + " (overridden: " + settings + ")";
}

}  // namespace lookahead
