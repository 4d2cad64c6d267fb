// Memoryless plants y = g(u) (paper Sec. II.A: Eqs. 1-2, 4, 9, Proposition 1 and Eq. 10).
//
// Questions: (1) does the discrete Newton-Raphson integrator u_n = u_{n-1} + (dg/du)^{-1} e_{n-1}
// reach a constant target quadratically? (2) along the continuous flow
// u' = alpha (dg/du)^{-1} (r(t) - g(u)) integrated by the loop integrator, is
// limsup |r - y| <= sup |r'| / alpha (Eq. 10) for sinusoidal references, alpha in {1, 5, 20}?
// Along the flow e = r - y obeys e' = r' - alpha e exactly, so for r = offset + a sin(omega t)
// the limit is |a| omega / sqrt(alpha^2 + omega^2) (reported as "continuous_limsup").
// Plants: cubic u^3 + u, tanh(u) + 0.5 u, and the coupled 2-D plant M u + 0.1 sin(u).
// Run:    memoryless [--out DIR] [--alpha A] [--loop-integrator NAME] [--dt H] [--quick]
//         (--quick: 15 s instead of 30 s; the limsup is the max over the last third)
// Writes: summary.json (cases "newton <plant>" and "flow <plant>, alpha = A"),
//         memoryless_newton.csv (iteration, residual per plant), memoryless_flow_<plant>.csv
//         (t, u, y, r, |r - y| per alpha), memoryless_flow_error.png/.svg (|r - y| per alpha,
//         log scale, with the bounds dashed), memoryless_newton.png/.svg (residual per
//         iteration, log scale), and a table on stdout.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/closed_loop_case.h"
#include "common/progress_reporter.h"
#include "common/study_options.h"
#include "lookahead/control/memoryless_newton.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/fixed_step_grid.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/simulation/simulation_config.h"
#include "lookahead/systems/memoryless_plant.h"

namespace {

using lookahead::Matrix;
using lookahead::Vector;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kNewtonIterations = 8;
constexpr double kOutputStep = 0.01;

// A plant with the targets of both experiments.
struct PlantSetup {
  std::string name;
  std::shared_ptr<lookahead::FunctionMemorylessPlant> plant;
  Vector constant_target;  // for the discrete iteration
  Vector offset;           // sinusoidal reference offset + amplitude sin(omega t)
  Vector amplitude;
  double omega = 1.0;
};

std::vector<PlantSetup> Plants() {
  std::vector<PlantSetup> plants;
  {
    PlantSetup p{"cubic", std::make_shared<lookahead::FunctionMemorylessPlant>(
                              lookahead::MakeCubicMemorylessPlant(1.0)),
                 Vector::Constant(1, 2.0), Vector::Constant(1, 1.0), Vector::Constant(1, 0.5)};
    plants.push_back(p);
  }
  {
    PlantSetup p{"tanh", std::make_shared<lookahead::FunctionMemorylessPlant>(
                             lookahead::MakeTanhMemorylessPlant(0.5)),
                 Vector::Constant(1, 1.0), Vector::Constant(1, 0.5), Vector::Constant(1, 0.4)};
    plants.push_back(p);
  }
  {
    Vector target(2), offset(2), amplitude(2);
    target << 1.0, 0.5;
    offset << 1.0, 0.5;
    amplitude << 0.5, 0.3;
    PlantSetup p{"coupled", std::make_shared<lookahead::FunctionMemorylessPlant>(
                                lookahead::MakeCoupledMemorylessPlant()),
                 target, offset, amplitude};
    plants.push_back(p);
  }
  return plants;
}

nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

struct NewtonRun {
  std::string plant;
  std::vector<double> residuals;  // |r - g(u_n)|, n = 0..N
  Vector final_input;
  double observed_order = kNaN;   // log(e_{n+1} / e_n) / log(e_n / e_{n-1}), last clean n
  int iterations_to_tolerance = -1;  // first n with residual <= 1e-12 |r|
};

NewtonRun RunNewton(const PlantSetup& setup) {
  const int k = setup.plant->dimension();
  const Vector u0 = Vector::Zero(k);
  const std::vector<Vector> iterates =
      lookahead::NewtonRaphsonIterates(*setup.plant, setup.constant_target, u0, kNewtonIterations);
  NewtonRun run;
  run.plant = setup.name;
  Vector y(k);
  for (const Vector& u : iterates) {
    setup.plant->Evaluate(u, y);
    run.residuals.push_back((setup.constant_target - y).norm());
  }
  run.final_input = iterates.back();
  const double scale = setup.constant_target.norm();
  for (std::size_t n = 0; n < run.residuals.size(); ++n) {
    if (run.residuals[n] <= 1e-12 * scale) {
      run.iterations_to_tolerance = static_cast<int>(n);
      break;
    }
  }
  // The order from three successive residuals still well above rounding (1e-13 |r|: the
  // residual of a double u near the root is ~eps |r| times the condition).
  for (std::size_t n = 1; n + 1 < run.residuals.size(); ++n) {
    const double e0 = run.residuals[n - 1];
    const double e1 = run.residuals[n];
    const double e2 = run.residuals[n + 1];
    if (e2 > 1e-13 * scale && e1 < e0 && e1 < 0.1 * scale) {
      run.observed_order = std::log(e2 / e1) / std::log(e1 / e0);
    }
  }
  return run;
}

struct FlowRun {
  std::string label;
  std::string plant;
  double alpha = 1.0;
  std::vector<double> time;
  Matrix inputs, outputs, references, rates;  // samples x k
  std::vector<double> error;                  // |r - y|
  double limsup_error = kNaN;  // max |r - y| over the last third
  double bound = kNaN;         // sup |r'| / alpha
  double continuous_limsup = kNaN;
  double mean_abs_error = kNaN;  // over the last third
  double max_abs_output = 0.0;
  double peak_abs_input = 0.0;
  double peak_abs_input_rate = 0.0;
  Vector final_output;
  bool diverged = false;
  double divergence_time = kNaN;
  std::string divergence_reason;
  lookahead::IntegratorStatistics loop;
};

FlowRun RunFlow(const PlantSetup& setup, double alpha, const lookahead::IntegratorConfig& loop,
                double t_final) {
  const int k = setup.plant->dimension();
  const lookahead::SinusoidReference reference(setup.offset, setup.amplitude, setup.omega);
  const lookahead::MemorylessNewtonFlow flow(*setup.plant, reference,
                                             lookahead::GainSchedule(alpha));
  auto integrator = lookahead::MakeIntegrator(loop);
  const lookahead::FixedStepGrid grid(0.0, t_final,
                                      lookahead::FixedStepSettings{kOutputStep, std::nullopt});
  const auto samples = static_cast<Eigen::Index>(grid.step_count() + 1);
  FlowRun run;
  run.plant = setup.name;
  run.alpha = alpha;
  run.label = "flow " + setup.name + ", alpha = " + lookahead::FormatNumber(alpha);
  run.inputs.resize(samples, k);
  run.outputs.resize(samples, k);
  run.references.resize(samples, k);
  run.rates = Matrix::Constant(samples, k, kNaN);
  Vector u = Vector::Zero(k);  // u(0) = 0: y(0) = g(0) = 0, far from r(0)
  Vector y(k), r(k), rate(k);
  const Vector no_input(0);
  Eigen::Index row = 0;
  try {
    for (std::int64_t j = 0;; ++j) {
      const double t = grid.time(j);
      setup.plant->Evaluate(u, y);
      reference.Value(t, r);
      run.time.push_back(t);
      run.inputs.row(row) = u.transpose();
      run.outputs.row(row) = y.transpose();
      run.references.row(row) = r.transpose();
      run.error.push_back((r - y).norm());
      flow.Dynamics(t, u, no_input, rate);
      run.rates.row(row) = rate.transpose();
      ++row;
      if (j == grid.step_count()) break;
      integrator->Advance(flow, t, grid.time(j + 1), no_input, u);
    }
  } catch (const lookahead::SolverError& error) {
    run.diverged = true;
    run.divergence_time = error.time();
    run.divergence_reason = error.what();
  } catch (const lookahead::SingularJacobianError& error) {
    run.diverged = true;
    run.divergence_time = error.time();
    run.divergence_reason = error.what();
  }
  for (Matrix* m : {&run.inputs, &run.outputs, &run.references, &run.rates}) {
    m->conservativeResize(row, Eigen::NoChange);
  }
  run.loop = integrator->statistics();
  // sup |r'| = |amplitude| omega (all components share the phase).
  const double sup_rate = setup.amplitude.norm() * std::abs(setup.omega);
  run.bound = sup_rate / alpha;
  run.continuous_limsup = sup_rate / std::hypot(alpha, setup.omega);
  run.final_output = run.outputs.bottomRows(1).transpose();
  for (Eigen::Index i = 0; i < row; ++i) {
    run.max_abs_output = std::max(run.max_abs_output, run.outputs.row(i).cwiseAbs().maxCoeff());
    run.peak_abs_input = std::max(run.peak_abs_input, run.inputs.row(i).cwiseAbs().maxCoeff());
    if (run.rates.row(i).allFinite()) {
      run.peak_abs_input_rate =
          std::max(run.peak_abs_input_rate, run.rates.row(i).cwiseAbs().maxCoeff());
    }
  }
  if (!run.diverged) {
    const double start = 2.0 * t_final / 3.0;
    double maximum = 0.0, sum = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < run.time.size(); ++i) {
      if (run.time[i] < start - 1e-9) continue;
      maximum = std::max(maximum, run.error[i]);
      sum += run.error[i];
      ++count;
    }
    run.limsup_error = maximum;
    run.mean_abs_error = sum / count;
  }
  return run;
}

// A positive value, or NaN for a log axis (zero cannot be drawn there).
double LogPlottable(double value) { return value > 0.0 ? value : kNaN; }

}  // namespace

// --dt must be a fixed loop step between kOutputStep / 10^4 and kOutputStep (a smaller step
// would take hours, 10^-12 overflowed the step count), checked before anything is written.
void CheckLoopFlags(const lookahead::StudyOptions& o) {
  lookahead::IntegratorConfig loop = o.LoopIntegratorConfig(lookahead::PaperLoopIntegratorConfig());
  if (o.dt) {
    if (!lookahead::IsFixedStepIntegratorName(loop.name)) {
      lookahead::ThrowInvalidArgument("command line", "--dt", lookahead::FormatNumber(*o.dt),
                                      "absent with the adaptive --loop-integrator " + loop.name);
    }
    constexpr double kMaxStepsPerOutputStep = 1e4;
    if (*o.dt > kOutputStep * (1.0 + 1e-12) || *o.dt < kOutputStep / kMaxStepsPerOutputStep) {
      lookahead::ThrowInvalidArgument("command line", "--dt", lookahead::FormatNumber(*o.dt),
                                      "between 1e-06 and the output step 0.01");
    }
    loop.step_size = *o.dt;
    loop.step_count.reset();
  }
  lookahead::ValidateIntegratorConfig(loop);
}

int main(int argc, char** argv) {
  lookahead::StudyDescription description;
  description.name = "memoryless";
  description.summary =
      "Memoryless plants y = g(u) (paper Sec. II.A): the discrete Newton-Raphson integrator on a "
      "constant target (quadratic convergence) and the continuous flow u' = alpha (dg/du)^-1 "
      "(r - g(u)) on sinusoids, limsup |r - y| against sup|r'| / alpha (Prop. 1, Eq. 10).";
  description.validate = [](const lookahead::StudyOptions& o) {
    // Flags of the lookahead do not apply to a plant without dynamics.
    const auto reject = [](bool given, const char* flag) {
      if (given) {
        lookahead::ThrowInvalidArgument("command line", flag, "given",
                                        "absent: memoryless plants have no lookahead");
      }
    };
    reject(o.T.has_value(), "--T");
    reject(o.preview.has_value(), "--preview");
    reject(o.lookahead_integrator.has_value(), "--lookahead-integrator");
    reject(o.lookahead_steps.has_value(), "--lookahead-steps");
    reject(o.sensitivity.has_value(), "--sensitivity");
    CheckLoopFlags(o);
  };
  return lookahead::RunStudy(argc, argv, description, [](const lookahead::StudyOptions& o) {
    lookahead::IntegratorConfig loop = o.LoopIntegratorConfig(lookahead::PaperLoopIntegratorConfig());
    if (o.dt && lookahead::IsFixedStepIntegratorName(loop.name)) {
      loop.step_size = *o.dt;
      loop.step_count.reset();
    }
    if (lookahead::IsFixedStepIntegratorName(loop.name) && loop.step_size &&
        *loop.step_size > kOutputStep * (1.0 + 1e-12)) {
      lookahead::ThrowInvalidArgument("command line", "--dt", lookahead::FormatNumber(*loop.step_size),
                                      "<= the output step 0.01");
    }
    lookahead::ValidateIntegratorConfig(loop);
    const double t_final = o.quick ? 15.0 : 30.0;
    std::vector<double> alphas{1.0, 5.0, 20.0};
    if (o.alpha) alphas = {*o.alpha};
    const std::vector<PlantSetup> plants = Plants();

    lookahead::JsonSummary summary("memoryless", o.command_line);
    summary.root()["options"] = o.ToJson();
    lookahead::ProgressReporter progress("memoryless", "cases",
                                         static_cast<long long>(plants.size() * (1 + alphas.size())));
    std::vector<NewtonRun> newton_runs;
    std::vector<std::vector<FlowRun>> flow_runs;
    for (const PlantSetup& setup : plants) {
      newton_runs.push_back(RunNewton(setup));
      progress.Advance();
      const NewtonRun& n = newton_runs.back();
      summary.AddCase(
          {{"label", "newton " + setup.name},
           {"params",
            {{"plant", setup.name},
             {"method", "discrete Newton-Raphson (Eqs. 1-2)"},
             {"target", lookahead::VectorToJson(setup.constant_target)},
             {"u0", lookahead::VectorToJson(Vector::Zero(setup.plant->dimension()))},
             {"iterations", kNewtonIterations}}},
           {"metrics",
            {{"residuals", n.residuals},
             {"final_residual", n.residuals.back()},
             {"final_input", lookahead::VectorToJson(n.final_input)},
             {"iterations_to_1e-12", n.iterations_to_tolerance},
             {"observed_order", Number(n.observed_order)}}}});
      flow_runs.emplace_back();
      for (double alpha : alphas) {
        flow_runs.back().push_back(RunFlow(setup, alpha, loop, t_final));
        progress.Advance();
        const FlowRun& f = flow_runs.back().back();
        const lookahead::SinusoidReference reference(setup.offset, setup.amplitude, setup.omega);
        summary.AddCase(
            {{"label", f.label},
             {"params",
              {{"plant", setup.name},
               {"method", "continuous Newton-Raphson flow (Eq. 9)"},
               {"reference", reference.Describe()},
               {"alpha", alpha},
               {"preview", "t"},
               {"loop_integrator", loop.name},
               {"dt", loop.step_size ? nlohmann::json(*loop.step_size) : nlohmann::json()},
               {"loop", {{"description", lookahead::DescribeIntegrator(loop)}}},
               {"t_final", t_final},
               {"limsup_window", {2.0 * t_final / 3.0, t_final}},
               {"u0", lookahead::VectorToJson(Vector::Zero(setup.plant->dimension()))}}},
             {"metrics",
              {{"limsup_error", Number(f.limsup_error)},
               {"bound", f.bound},
               {"bound_holds", !f.diverged && f.limsup_error <= f.bound},
               {"continuous_limsup", f.continuous_limsup},
               {"mean_abs_error", Number(f.mean_abs_error)},
               {"max_abs_output", f.max_abs_output},
               {"final_output", lookahead::VectorToJson(f.final_output)},
               {"diverged", f.diverged},
               {"divergence_time", Number(f.divergence_time)},
               {"divergence_reason", f.divergence_reason},
               {"peak_abs_input", f.peak_abs_input},
               {"peak_abs_input_rate", f.peak_abs_input_rate}}},
             {"statistics",
              {{"loop", {{"steps", f.loop.steps}, {"rhs_evaluations", f.loop.rhs_evaluations}}}}}});
      }
    }
    progress.Finish();
    summary.Write(o.out / "summary.json");

    // CSV: the Newton residuals, and each plant's flows side by side.
    {
      std::vector<std::string> header{"iteration"};
      for (const NewtonRun& n : newton_runs) header.push_back("residual_" + n.plant);
      lookahead::CsvTable table(header);
      for (int i = 0; i <= kNewtonIterations; ++i) {
        std::vector<double> row{static_cast<double>(i)};
        for (const NewtonRun& n : newton_runs) row.push_back(n.residuals[static_cast<std::size_t>(i)]);
        table.AddRow(row);
      }
      table.WriteCsv(o.out / "memoryless_newton.csv");
    }
    for (const std::vector<FlowRun>& runs : flow_runs) {
      std::vector<std::string> header{"t"};
      const Eigen::Index k = runs.front().inputs.cols();
      for (const FlowRun& f : runs) {
        const std::string a = "_alpha" + lookahead::FormatNumber(f.alpha);
        for (Eigen::Index c = 0; c < k; ++c) header.push_back("u" + std::to_string(c + 1) + a);
        for (Eigen::Index c = 0; c < k; ++c) header.push_back("y" + std::to_string(c + 1) + a);
        for (Eigen::Index c = 0; c < k; ++c) header.push_back("r" + std::to_string(c + 1) + a);
        header.push_back("error" + a);
      }
      lookahead::CsvTable table(header);
      for (std::size_t i = 0; i < runs.front().time.size(); ++i) {
        std::vector<double> row{runs.front().time[i]};
        const auto r = static_cast<Eigen::Index>(i);
        for (const FlowRun& f : runs) {
          const bool have = r < f.inputs.rows();
          for (const Matrix* m : {&f.inputs, &f.outputs, &f.references}) {
            for (Eigen::Index c = 0; c < k; ++c) row.push_back(have ? (*m)(r, c) : kNaN);
          }
          row.push_back(have ? f.error[i] : kNaN);
        }
        table.AddRow(row);
      }
      table.WriteCsv(o.out / ("memoryless_flow_" + runs.front().plant + ".csv"));
    }

    // Figure: |r - y| over time, one panel per plant, log scale, bounds dashed.
    lookahead::MultiPanelFigure error_figure;
    error_figure.title = "Continuous Newton-Raphson flow: |r - y| (solid) and the bound sup|r'|/α "
                         "of Eq. 10 (dashed, same colour); log scale, dips are zero crossings";
    error_figure.columns = 3;
    const std::vector<std::string> colors{"#0072B2", "#D55E00", "#009E73", "#CC79A7"};
    for (const std::vector<FlowRun>& runs : flow_runs) {
      lookahead::Figure f;
      f.title = runs.front().plant + " plant";
      f.x_label = "t (s)";
      f.y_label = "|r - y|";
      f.log_y = true;
      f.y_range = lookahead::AxisRange{1e-4, 3.0};
      f.vary_dash_types = false;
      f.legend = lookahead::LegendPosition::kBelow;
      for (std::size_t a = 0; a < runs.size(); ++a) {
        const FlowRun& run = runs[a];
        lookahead::Series s;
        s.label = "α = " + lookahead::FormatNumber(run.alpha);
        s.color = colors[a % colors.size()];
        s.line_width = 1.5;
        for (std::size_t i = 0; i < run.time.size(); ++i) {
          s.x.push_back(run.time[i]);
          s.y.push_back(LogPlottable(run.error[i]));
        }
        f.series.push_back(s);
        char bound_label[48];
        std::snprintf(bound_label, sizeof bound_label, "bound sup|r'|/α = %.3g", run.bound);
        lookahead::Series bound{bound_label,
                                {0.0, t_final}, {run.bound, run.bound}, "dashed",
                                colors[a % colors.size()], 1.5};
        f.series.push_back(bound);
      }
      error_figure.panels.push_back(f);
    }
    lookahead::RenderOptions error_options;
    error_options.width = 1500;
    error_options.height = 560;
    error_options.font_size = 12;
    lookahead::RenderFigure(error_figure, o.out / "memoryless_flow_error", error_options);

    lookahead::Figure newton_figure;
    newton_figure.title =
        "Discrete Newton-Raphson (Eqs. 1-2), constant target (exact zeros not drawn)";
    newton_figure.x_label = "iteration n";
    newton_figure.y_label = "residual |r - g(u_n)| (log scale)";
    newton_figure.log_y = true;
    for (const NewtonRun& n : newton_runs) {
      lookahead::Series s;
      s.label = n.plant;
      s.style = "linespoints";
      for (std::size_t i = 0; i < n.residuals.size(); ++i) {
        s.x.push_back(static_cast<double>(i));
        s.y.push_back(LogPlottable(n.residuals[i]));
      }
      newton_figure.series.push_back(s);
    }
    lookahead::RenderFigure(newton_figure, o.out / "memoryless_newton");

    std::printf("memoryless: discrete Newton-Raphson from u0 = 0 (%d iterations)\n",
                kNewtonIterations);
    std::printf("%-12s %14s %12s %14s\n", "plant", "final resid.", "iters<1e-12", "observed order");
    for (const NewtonRun& n : newton_runs) {
      std::printf("%-12s %14.3g %12d %14.3g\n", n.plant.c_str(), n.residuals.back(),
                  n.iterations_to_tolerance, n.observed_order);
    }
    std::printf("\ncontinuous flow, %s, limsup = max |r - y| over [%g, %g] s\n",
                lookahead::DescribeIntegrator(loop).c_str(), 2.0 * t_final / 3.0, t_final);
    std::printf("%-28s %12s %12s %12s %7s %12s\n", "case", "limsup|e|", "bound", "continuous",
                "holds", "peak|u'|");
    for (const std::vector<FlowRun>& runs : flow_runs) {
      for (const FlowRun& f : runs) {
        std::printf("%-28s %12.4g %12.4g %12.4g %7s %12.4g\n", f.label.c_str(), f.limsup_error,
                    f.bound, f.continuous_limsup,
                    !f.diverged && f.limsup_error <= f.bound ? "yes" : "no",
                    f.peak_abs_input_rate);
      }
    }
    return 0;
  });
}
