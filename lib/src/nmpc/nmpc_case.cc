#include "lookahead/nmpc/nmpc_case.h"

#include <chrono>
#include <cmath>

#include "lookahead/control/input_limits.h"
#include "lookahead/core/validation.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/nmpc_options_report.h"

namespace lookahead {

NmpcCaseRun RunNmpcCase(const ClosedLoopCase& spec, const NmpcOptions& options) {
  if (!spec.simulation.sample_period) {
    ThrowInvalidArgument("NmpcCase " + spec.label, "sample_period", "unset",
                         "set: the NMPC's shooting interval and sample period");
  }
  const auto start = std::chrono::steady_clock::now();
  const Plant& model = spec.model ? *spec.model : *spec.plant;
  NmpcController controller(model, *spec.reference, spec.predictor.lookahead,
                            *spec.simulation.sample_period, options);
  const Vector x0 = spec.x0.size() ? spec.x0 : Vector::Zero(spec.plant->state_dimension());
  const Vector u0 = spec.u0.size() ? spec.u0 : Vector::Zero(spec.plant->input_dimension());
  NmpcCaseRun result{spec, options, {}, {}, 0.0, 0.0};
  result.run = SimulateNmpc(*spec.plant, controller, *spec.reference, x0, u0,
                            SimulationConfigOf(spec));
  result.metrics = ComputeMetrics(result.run.trajectory, ErrorWindowOf(spec));
  InputLimits box;
  box.lower = options.input_lower;
  box.upper = options.input_upper;
  result.input_limit_violation =
      MaxLimitViolation(box, result.run.trajectory.states, result.run.trajectory.inputs);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace {

nlohmann::json ComputeToJson(const NmpcComputeStatistics& compute) {
  nlohmann::json statuses = nlohmann::json::object();
  for (const auto& [status, count] : compute.statuses) statuses[status] = count;
  return {{"solves", compute.solves},
          {"median_cpu_us", compute.median_cpu_us},
          {"p95_cpu_us", compute.p95_cpu_us},
          {"p99_cpu_us", compute.p99_cpu_us},
          {"max_cpu_us", compute.max_cpu_us},
          {"mean_iterations", compute.mean_iterations},
          {"max_iterations", compute.max_iterations},
          {"failures", compute.failures},
          {"budget_exceeded", compute.budget_exceeded},
          {"iteration_limited", compute.iteration_limited},
          {"statuses", statuses}};
}

}  // namespace

nlohmann::json NmpcCaseRunToJson(const NmpcCaseRun& run) {
  const ClosedLoopCase& spec = run.spec;
  const TrackingMetrics& m = run.metrics;
  const SimulationResult& trajectory = run.run.trajectory;
  return {{"label", spec.label},
          {"params",
           {{"controller", "nmpc"},
            {"plant", spec.plant->name()},
            {"reference", spec.reference->Describe()},
            {"nmpc", NmpcOptionsToJson(run.options)},
            {"loop_integrator", DescribeIntegrator(spec.simulation.loop)},
            {"lookahead_integrator", DescribeIntegrator(spec.predictor.lookahead)},
            {"sample_period", *spec.simulation.sample_period},
            {"t_final", spec.simulation.t_final}}},
          {"metrics",
           {{"error_integral", m.error_integral},
            {"error_window", {m.error_window[0], m.error_window[1]}},
            {"mean_abs_error", m.mean_abs_error},
            {"max_abs_output", m.max_abs_output},
            {"final_output", VectorToJson(m.final_output)},
            {"peak_abs_input", m.peak_abs_input},
            {"input_limit_violation", run.input_limit_violation},
            {"diverged", m.diverged},
            {"divergence_time", m.divergence_time},
            {"divergence_reason", trajectory.divergence_reason},
            {"wall_seconds", run.wall_seconds},
            {"compute", ComputeToJson(run.run.compute)}}}};
}

ClosedLoopCaseRun AsClosedLoopCaseRun(const NmpcCaseRun& run) {
  return ClosedLoopCaseRun{run.spec, run.run.trajectory, run.metrics, run.wall_seconds};
}

}  // namespace lookahead
