#include "lookahead/simulation/memoryless_experiment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lookahead/control/memoryless_newton.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "lookahead/kernels/fixed_step_grid.h"

namespace lookahead {

namespace {

constexpr double kMemorylessNaN = std::numeric_limits<double>::quiet_NaN();

// Records sample `row` at time t: u, y = g(u), r(t), |r - y| and the flow's rate u'.
void RecordSample(const MemorylessPlant& plant, const Reference& reference,
                  const MemorylessNewtonFlow& flow, double t, const Vector& u, Eigen::Index row,
                  MemorylessFlowRun& run, Vector& y, Vector& r, Vector& rate) {
  plant.Evaluate(u, y);
  reference.Value(t, r);
  run.time.push_back(t);
  run.inputs.row(row) = u.transpose();
  run.outputs.row(row) = y.transpose();
  run.references.row(row) = r.transpose();
  run.error.push_back((r - y).norm());
  flow.Dynamics(t, u, Vector(0), rate);
  run.rates.row(row) = rate.transpose();
}

// The peaks over the recorded samples, and limsup and mean of |r - y| over the window.
void ComputeMemorylessMetrics(const MemorylessFlowSettings& settings, MemorylessFlowRun& run) {
  const Eigen::Index samples = run.inputs.rows();
  run.final_output = samples > 0 ? Vector(run.outputs.bottomRows(1).transpose()) : Vector();
  for (Eigen::Index i = 0; i < samples; ++i) {
    run.max_abs_output = std::max(run.max_abs_output, run.outputs.row(i).cwiseAbs().maxCoeff());
    run.peak_abs_input = std::max(run.peak_abs_input, run.inputs.row(i).cwiseAbs().maxCoeff());
    if (run.rates.row(i).allFinite()) {
      run.peak_abs_input_rate =
          std::max(run.peak_abs_input_rate, run.rates.row(i).cwiseAbs().maxCoeff());
    }
  }
  run.limsup_error = kMemorylessNaN;
  run.mean_abs_error = kMemorylessNaN;
  if (!run.diverged) {
    double maximum = 0.0, sum = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < run.time.size(); ++i) {
      if (run.time[i] < run.window_start - 1e-9) continue;
      maximum = std::max(maximum, run.error[i]);
      sum += run.error[i];
      ++count;
    }
    run.limsup_error = maximum;
    run.mean_abs_error = sum / count;
  }
  run.bound = settings.sup_reference_rate
                  ? *settings.sup_reference_rate / settings.gain.final_alpha()
                  : kMemorylessNaN;
  run.bound_holds = !run.diverged && run.limsup_error <= run.bound;
}

}  // namespace

NewtonRaphsonRun RunNewtonRaphson(const MemorylessPlant& plant, const VectorConstRef& target,
                                  const VectorConstRef& u0, int iterations, double tolerance,
                                  double order_floor) {
  RequireNonNegative("RunNewtonRaphson", "tolerance", tolerance);
  RequireNonNegative("RunNewtonRaphson", "order_floor", order_floor);
  NewtonRaphsonRun run;
  run.iterates = NewtonRaphsonIterates(plant, target, u0, iterations);
  Vector y(plant.dimension());
  for (const Vector& u : run.iterates) {
    plant.Evaluate(u, y);
    run.residuals.push_back((target - y).norm());
  }
  run.final_input = run.iterates.back();
  const double scale = target.norm();
  for (std::size_t n = 0; n < run.residuals.size(); ++n) {
    if (run.residuals[n] <= tolerance * scale) {
      run.iterations_to_tolerance = static_cast<int>(n);
      break;
    }
  }
  run.observed_order = kMemorylessNaN;
  for (std::size_t n = 1; n + 1 < run.residuals.size(); ++n) {
    const double e0 = run.residuals[n - 1];
    const double e1 = run.residuals[n];
    const double e2 = run.residuals[n + 1];
    if (e2 > order_floor * scale && e1 < e0 && e1 < 0.1 * scale) {
      run.observed_order = std::log(e2 / e1) / std::log(e1 / e0);
    }
  }
  return run;
}

void ValidateMemorylessFlowSettings(const MemorylessFlowSettings& settings) {
  constexpr char kContext[] = "MemorylessFlowSettings";
  RequirePositive(kContext, "t_final", settings.t_final);
  RequirePositive(kContext, "output_step", settings.output_step);
  if (settings.output_step > settings.t_final) {
    ThrowInvalidArgument(kContext, "output_step", FormatNumber(settings.output_step),
                         "<= t_final = " + FormatNumber(settings.t_final));
  }
  if (settings.window_start &&
      !(*settings.window_start >= 0.0 && *settings.window_start <= settings.t_final)) {
    ThrowInvalidArgument(kContext, "window_start", FormatNumber(*settings.window_start),
                         "in [0, t_final = " + FormatNumber(settings.t_final) + "]");
  }
  if (settings.sup_reference_rate) {
    RequireNonNegative(kContext, "sup_reference_rate", *settings.sup_reference_rate);
  }
  RequireFinite(kContext, "u0", settings.u0);
  ValidateIntegratorConfig(settings.loop);
  if (IsFixedStepIntegratorName(settings.loop.name) && settings.loop.step_size &&
      *settings.loop.step_size > settings.output_step * (1.0 + 1e-12)) {
    ThrowInvalidArgument(kContext, "loop.step_size", FormatNumber(*settings.loop.step_size),
                         "<= output_step = " + FormatNumber(settings.output_step));
  }
}

MemorylessFlowRun RunMemorylessFlow(const MemorylessPlant& plant, const Reference& reference,
                                    const MemorylessFlowSettings& settings) {
  ValidateMemorylessFlowSettings(settings);
  const int k = plant.dimension();
  Vector u = settings.u0.size() == 0 ? Vector::Zero(k) : settings.u0;
  RequireDimension("MemorylessFlowSettings", "u0", u.size(), k);
  const MemorylessNewtonFlow flow(plant, reference, settings.gain);  // checks the dimensions
  auto integrator = MakeIntegrator(settings.loop);
  const FixedStepGrid grid(0.0, settings.t_final,
                           FixedStepSettings{settings.output_step, std::nullopt});
  const auto samples = static_cast<Eigen::Index>(grid.step_count() + 1);
  MemorylessFlowRun run;
  run.window_start = settings.window_start.value_or(2.0 * settings.t_final / 3.0);
  run.inputs.resize(samples, k);
  run.outputs.resize(samples, k);
  run.references.resize(samples, k);
  run.rates = Matrix::Constant(samples, k, kMemorylessNaN);
  run.divergence_time = kMemorylessNaN;
  Vector y(k), r(k), rate(k);
  Eigen::Index row = 0;
  try {
    for (std::int64_t j = 0;; ++j) {
      const double t = grid.time(j);
      RecordSample(plant, reference, flow, t, u, row, run, y, r, rate);
      ++row;
      if (j == grid.step_count()) break;
      integrator->Advance(flow, t, grid.time(j + 1), Vector(0), u);
    }
  } catch (const SolverError& error) {
    run.diverged = true;
    run.status = RunStatusOfError(error);
    run.divergence_time = error.time();
    run.divergence_reason = error.what();
  } catch (const SingularJacobianError& error) {
    run.diverged = true;
    run.status = RunStatusOfError(error);
    run.divergence_time = error.time();
    run.divergence_reason = error.what();
  }
  // A failure inside a sample (the rate's dg/du) leaves that sample out of every series.
  for (Matrix* m : {&run.inputs, &run.outputs, &run.references, &run.rates}) {
    m->conservativeResize(row, Eigen::NoChange);
  }
  run.time.resize(static_cast<std::size_t>(row));
  run.error.resize(static_cast<std::size_t>(row));
  run.loop = integrator->statistics();
  ComputeMemorylessMetrics(settings, run);
  return run;
}

}  // namespace lookahead
