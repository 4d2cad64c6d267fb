// Memoryless plants y = g(u) (paper Sec. II.A: Eqs. 1-2, 4, 9, Proposition 1 and Eq. 10).
//
// Questions: (1) does the discrete Newton-Raphson integrator u_n = u_{n-1} + (dg/du)^{-1} e_{n-1}
// reach a constant target quadratically? (2) along the continuous flow
// u' = alpha (dg/du)^{-1} (r(t) - g(u)) integrated by the loop integrator, is
// limsup |r - y| <= sup |r'| / alpha (Eq. 10) for sinusoidal references, alpha in {1, 5, 20}?
// Along the flow e = r - y obeys e' = r' - alpha e exactly, so for r = offset + a sin(omega t)
// the limit is |a| omega / sqrt(alpha^2 + omega^2) (reported as "continuous_limsup").
// Both experiments are library calls (RunNewtonRaphson, RunMemorylessFlow in
// simulation/memoryless_experiment.h); this file adds the plants, JSON, CSV, figures, tables.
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
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/validation.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/simulation/memoryless_experiment.h"
#include "lookahead/simulation/simulation_config.h"
#include "lookahead/systems/memoryless_plant.h"

namespace {

using lookahead::Matrix;
using lookahead::NumberOrNull;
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

// One flow case of a plant: alpha, the continuous-time limit of |r - y| and the run.
struct FlowCase {
  std::string label;
  std::string plant;
  double alpha = 1.0;
  double continuous_limsup = kNaN;  // |a| omega / sqrt(alpha^2 + omega^2)
  lookahead::MemorylessFlowRun run;
};

lookahead::SinusoidReference ReferenceOf(const PlantSetup& setup) {
  return lookahead::SinusoidReference(setup.offset, setup.amplitude, setup.omega);
}

FlowCase RunFlow(const PlantSetup& setup, double alpha, const lookahead::IntegratorConfig& loop,
                 double t_final) {
  // sup |r'| = |amplitude| omega (all components share the phase).
  const double sup_rate = setup.amplitude.norm() * std::abs(setup.omega);
  lookahead::MemorylessFlowSettings settings;
  settings.gain = lookahead::GainSchedule(alpha);
  settings.loop = loop;
  settings.t_final = t_final;
  settings.output_step = kOutputStep;
  settings.sup_reference_rate = sup_rate;  // u(0) = 0: y(0) = g(0) = 0, far from r(0)
  FlowCase c;
  c.plant = setup.name;
  c.alpha = alpha;
  c.label = "flow " + setup.name + ", alpha = " + lookahead::FormatNumber(alpha);
  c.continuous_limsup = sup_rate / std::hypot(alpha, setup.omega);
  c.run = lookahead::RunMemorylessFlow(*setup.plant, ReferenceOf(setup), settings);
  return c;
}

nlohmann::json NewtonCaseJson(const PlantSetup& setup, const lookahead::NewtonRaphsonRun& n) {
  return {{"label", "newton " + setup.name},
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
            {"observed_order", NumberOrNull(n.observed_order)}}}};
}

nlohmann::json FlowCaseJson(const PlantSetup& setup, const FlowCase& c,
                            const lookahead::IntegratorConfig& loop, double t_final) {
  const lookahead::MemorylessFlowRun& f = c.run;
  return {{"label", c.label},
          {"params",
           {{"plant", setup.name},
            {"method", "continuous Newton-Raphson flow (Eq. 9)"},
            {"reference", ReferenceOf(setup).Describe()},
            {"alpha", c.alpha},
            {"preview", "t"},
            {"loop_integrator", loop.name},
            {"dt", loop.step_size ? nlohmann::json(*loop.step_size) : nlohmann::json()},
            {"loop", {{"description", lookahead::DescribeIntegrator(loop)}}},
            {"t_final", t_final},
            {"limsup_window", {2.0 * t_final / 3.0, t_final}},
            {"u0", lookahead::VectorToJson(Vector::Zero(setup.plant->dimension()))}}},
          {"metrics",
           {{"limsup_error", NumberOrNull(f.limsup_error)},
            {"bound", f.bound},
            {"bound_holds", f.bound_holds},
            {"continuous_limsup", c.continuous_limsup},
            {"mean_abs_error", NumberOrNull(f.mean_abs_error)},
            {"max_abs_output", f.max_abs_output},
            {"final_output", lookahead::VectorToJson(f.final_output)},
            {"diverged", f.diverged},
            {"status", lookahead::RunStatusName(f.status)},
            {"divergence_time", NumberOrNull(f.divergence_time)},
            {"divergence_reason", f.divergence_reason},
            {"peak_abs_input", f.peak_abs_input},
            {"peak_abs_input_rate", f.peak_abs_input_rate}}},
          {"statistics",
           {{"loop", {{"steps", f.loop.steps}, {"rhs_evaluations", f.loop.rhs_evaluations}}}}}};
}

// A positive value, or NaN for a log axis (zero cannot be drawn there).
double LogPlottable(double value) { return value > 0.0 ? value : kNaN; }

// The Newton residuals of every plant, one column per plant.
void WriteNewtonCsv(const std::vector<PlantSetup>& plants,
                    const std::vector<lookahead::NewtonRaphsonRun>& newton_runs,
                    const std::filesystem::path& path) {
  std::vector<std::string> header{"iteration"};
  for (const PlantSetup& p : plants) header.push_back("residual_" + p.name);
  lookahead::CsvTable table(header);
  for (int i = 0; i <= kNewtonIterations; ++i) {
    std::vector<double> row{static_cast<double>(i)};
    for (const auto& n : newton_runs) row.push_back(n.residuals[static_cast<std::size_t>(i)]);
    table.AddRow(row);
  }
  table.WriteCsv(path);
}

// One plant's flows side by side: t, then u, y, r, error per alpha.
void WriteFlowCsv(const std::vector<FlowCase>& cases, const std::filesystem::path& path) {
  std::vector<std::string> header{"t"};
  const Eigen::Index k = cases.front().run.inputs.cols();
  for (const FlowCase& c : cases) {
    const std::string a = "_alpha" + lookahead::FormatNumber(c.alpha);
    for (Eigen::Index col = 0; col < k; ++col) header.push_back("u" + std::to_string(col + 1) + a);
    for (Eigen::Index col = 0; col < k; ++col) header.push_back("y" + std::to_string(col + 1) + a);
    for (Eigen::Index col = 0; col < k; ++col) header.push_back("r" + std::to_string(col + 1) + a);
    header.push_back("error" + a);
  }
  lookahead::CsvTable table(header);
  for (std::size_t i = 0; i < cases.front().run.time.size(); ++i) {
    std::vector<double> row{cases.front().run.time[i]};
    const auto r = static_cast<Eigen::Index>(i);
    for (const FlowCase& c : cases) {
      const lookahead::MemorylessFlowRun& f = c.run;
      const bool have = r < f.inputs.rows();
      for (const Matrix* m : {&f.inputs, &f.outputs, &f.references}) {
        for (Eigen::Index col = 0; col < k; ++col) row.push_back(have ? (*m)(r, col) : kNaN);
      }
      row.push_back(have ? f.error[i] : kNaN);
    }
    table.AddRow(row);
  }
  table.WriteCsv(path);
}

// |r - y| over time, one panel per plant, log scale, bounds dashed.
void RenderFlowErrors(const std::vector<std::vector<FlowCase>>& flow_cases, double t_final,
                      const std::filesystem::path& stem) {
  lookahead::MultiPanelFigure error_figure;
  error_figure.title = "Continuous Newton-Raphson flow: |r - y| (solid) and the bound sup|r'|/α "
                       "of Eq. 10 (dashed, same colour); log scale, dips are zero crossings";
  error_figure.columns = 3;
  const std::vector<std::string> colors{"#0072B2", "#D55E00", "#009E73", "#CC79A7"};
  for (const std::vector<FlowCase>& cases : flow_cases) {
    lookahead::Figure f;
    f.title = cases.front().plant + " plant";
    f.x_label = "t (s)";
    f.y_label = "|r - y|";
    f.log_y = true;
    f.y_range = lookahead::AxisRange{1e-4, 3.0};
    f.vary_dash_types = false;
    f.legend = lookahead::LegendPosition::kBelow;
    for (std::size_t a = 0; a < cases.size(); ++a) {
      const lookahead::MemorylessFlowRun& run = cases[a].run;
      lookahead::Series s;
      s.label = "α = " + lookahead::FormatNumber(cases[a].alpha);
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
  lookahead::RenderFigure(error_figure, stem, error_options);
}

void RenderNewton(const std::vector<PlantSetup>& plants,
                  const std::vector<lookahead::NewtonRaphsonRun>& newton_runs,
                  const std::filesystem::path& stem) {
  lookahead::Figure newton_figure;
  newton_figure.title =
      "Discrete Newton-Raphson (Eqs. 1-2), constant target (exact zeros not drawn)";
  newton_figure.x_label = "iteration n";
  newton_figure.y_label = "residual |r - g(u_n)| (log scale)";
  newton_figure.log_y = true;
  for (std::size_t p = 0; p < plants.size(); ++p) {
    lookahead::Series s;
    s.label = plants[p].name;
    s.style = "linespoints";
    const std::vector<double>& residuals = newton_runs[p].residuals;
    for (std::size_t i = 0; i < residuals.size(); ++i) {
      s.x.push_back(static_cast<double>(i));
      s.y.push_back(LogPlottable(residuals[i]));
    }
    newton_figure.series.push_back(s);
  }
  lookahead::RenderFigure(newton_figure, stem);
}

void PrintTables(const std::vector<PlantSetup>& plants,
                 const std::vector<lookahead::NewtonRaphsonRun>& newton_runs,
                 const std::vector<std::vector<FlowCase>>& flow_cases,
                 const lookahead::IntegratorConfig& loop, double t_final) {
  std::printf("memoryless: discrete Newton-Raphson from u0 = 0 (%d iterations)\n",
              kNewtonIterations);
  std::printf("%-12s %14s %12s %14s\n", "plant", "final resid.", "iters<1e-12", "observed order");
  for (std::size_t p = 0; p < plants.size(); ++p) {
    const lookahead::NewtonRaphsonRun& n = newton_runs[p];
    std::printf("%-12s %14.3g %12d %14.3g\n", plants[p].name.c_str(), n.residuals.back(),
                n.iterations_to_tolerance, n.observed_order);
  }
  std::printf("\ncontinuous flow, %s, limsup = max |r - y| over [%g, %g] s\n",
              lookahead::DescribeIntegrator(loop).c_str(), 2.0 * t_final / 3.0, t_final);
  std::printf("%-28s %12s %12s %12s %7s %12s\n", "case", "limsup|e|", "bound", "continuous",
              "holds", "peak|u'|");
  for (const std::vector<FlowCase>& cases : flow_cases) {
    for (const FlowCase& c : cases) {
      const lookahead::MemorylessFlowRun& f = c.run;
      std::printf("%-28s %12.4g %12.4g %12.4g %7s %12.4g\n", c.label.c_str(), f.limsup_error,
                  f.bound, c.continuous_limsup, f.bound_holds ? "yes" : "no",
                  f.peak_abs_input_rate);
    }
  }
}

// The loop integrator of the flow: the paper's Euler dt = 0.01 unless the flags change it.
// --dt must be a fixed loop step between kOutputStep / 10^4 and kOutputStep (a smaller step
// would take hours, 10^-12 overflowed the step count).
lookahead::IntegratorConfig FlowLoop(const lookahead::StudyOptions& o) {
  lookahead::IntegratorConfig loop = o.LoopIntegratorConfig(lookahead::PaperLoopIntegratorConfig());
  if (const std::optional<double> dt = o.Number("dt")) {
    if (!lookahead::IsFixedStepIntegratorName(loop.name)) {
      lookahead::ThrowInvalidArgument("command line", "--dt", lookahead::FormatNumber(*dt),
                                      "absent with the adaptive --loop-integrator " + loop.name);
    }
    constexpr double kMaxStepsPerOutputStep = 1e4;
    if (*dt > kOutputStep * (1.0 + 1e-12) || *dt < kOutputStep / kMaxStepsPerOutputStep) {
      lookahead::ThrowInvalidArgument("command line", "--dt", lookahead::FormatNumber(*dt),
                                      "between 1e-06 and the output step 0.01");
    }
    loop.step_size = *dt;
    loop.step_count.reset();
  }
  lookahead::ValidateIntegratorConfig(loop);
  return loop;
}

int Run(const lookahead::StudyOptions& o) {
  const lookahead::IntegratorConfig loop = FlowLoop(o);
  const double t_final = o.quick ? 15.0 : 30.0;
  std::vector<double> alphas{1.0, 5.0, 20.0};
  if (o.Has("alpha")) alphas = {*o.Number("alpha")};
  const std::vector<PlantSetup> plants = Plants();

  lookahead::JsonSummary summary("memoryless", o.command_line);
  summary.root()["options"] = o.ToJson();
  lookahead::ProgressReporter progress("memoryless", "cases",
                                       static_cast<long long>(plants.size() * (1 + alphas.size())));
  std::vector<lookahead::NewtonRaphsonRun> newton_runs;
  std::vector<std::vector<FlowCase>> flow_cases;
  for (const PlantSetup& setup : plants) {
    const int k = setup.plant->dimension();
    newton_runs.push_back(lookahead::RunNewtonRaphson(*setup.plant, setup.constant_target,
                                                      Vector::Zero(k), kNewtonIterations));
    progress.Advance();
    summary.AddCase(NewtonCaseJson(setup, newton_runs.back()));
    flow_cases.emplace_back();
    for (double alpha : alphas) {
      flow_cases.back().push_back(RunFlow(setup, alpha, loop, t_final));
      progress.Advance();
      summary.AddCase(FlowCaseJson(setup, flow_cases.back().back(), loop, t_final));
    }
  }
  progress.Finish();
  summary.Write(o.out / "summary.json");

  WriteNewtonCsv(plants, newton_runs, o.out / "memoryless_newton.csv");
  for (const std::vector<FlowCase>& cases : flow_cases) {
    WriteFlowCsv(cases, o.out / ("memoryless_flow_" + cases.front().plant + ".csv"));
  }
  RenderFlowErrors(flow_cases, t_final, o.out / "memoryless_flow_error");
  RenderNewton(plants, newton_runs, o.out / "memoryless_newton");
  PrintTables(plants, newton_runs, flow_cases, loop, t_final);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  lookahead::StudyDescription description;
  description.name = "memoryless";
  description.summary =
      "Memoryless plants y = g(u) (paper Sec. II.A): the discrete Newton-Raphson integrator on a "
      "constant target (quadratic convergence) and the continuous flow u' = alpha (dg/du)^-1 "
      "(r - g(u)) on sinusoids, limsup |r - y| against sup|r'| / alpha (Prop. 1, Eq. 10).";
  // Settings of the lookahead and the prediction do not apply to a plant without dynamics.
  description.setting_groups = {lookahead::SettingGroup::kLoop, lookahead::SettingGroup::kGain};
  description.settings_refused_why =
      "a memoryless plant y = g(u) runs the paper's flow only, with no lookahead";
  description.validate = [](const lookahead::StudyOptions& o) { FlowLoop(o); };
  return lookahead::RunStudy(argc, argv, description, Run);
}
