// Paper Fig. 2: the position example with drag tracking a ramp (Sec. III.A, Eqs. 26-31).
//
// Plant x1' = x2 - r, x2' = a x2 + u with a = -1, r = 2 (ramp coordinates: x1 = y - r t, the
// target is x1 -> 0), cases T = 1 (stable), T = 0.5 (Prop. 2's boundary: the paper sees growing
// oscillations) and T = 0.53 (where the paper sees the undamped oscillation). Besides the
// tracking metrics each case reports
//   spectral_radius: of the Jacobian of one step of the simulated discrete loop z_{n+1} =
//     Phi(z_n), z = (x1, x2, u), by central differences of one loop step (exact: the map is
//     affine for this LTI plant); > 1 means the simulated loop is unstable;
//   implied_growth_rate: ln(spectral_radius) / dt, the per-second rate that radius implies;
//   envelope_growth_rate: least-squares slope of ln|x1| at the local maxima of |x1| over the
//     second half of the run (positive: growing oscillation; null with fewer than 3 peaks);
//   continuous_max_real_eigenvalue: max Re of the eigenvalues of Phi_T (Eq. 30), the
//     continuous-time loop of Prop. 2 (0 at T = 1 / (alpha - a) = 0.5);
// and, for the whole study, discrete_critical_horizon: the T where spectral_radius crosses 1
// (bisection), beside continuous_critical_horizon = 1 / (alpha - a).
// Run:    position_ramp [--out DIR] [--quick] [shared flags, see --help]
// Writes: DIR/summary.json, DIR/<case>.csv, DIR/position_ramp.{png,svg} (x1(t), Fig. 2),
//         DIR/position_ramp_error.{png,svg} (|x1(t)| on a log axis); a table on stdout.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "common/closed_loop_case.h"
#include "common/closed_loop_study.h"
#include "common/study_options.h"
#include "lookahead/analysis/discrete_step_jacobian.h"
#include "lookahead/analysis/envelope_growth_rate.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/systems/lti_plant.h"

namespace {

using namespace lookahead;

constexpr double kDrag = -1.0;      // a
constexpr double kRampSlope = 2.0;  // r
constexpr double kFullRun = 40.0;   // s: shows the T = 0.5 envelope growing by a visible factor
constexpr double kQuickRun = 10.0;  // s

struct StabilityMeasures {
  std::optional<double> spectral_radius;
  std::optional<double> implied_growth_rate;
  std::optional<double> envelope_growth_rate;
  double continuous_max_real_eigenvalue = 0.0;
};

nlohmann::json OptionalJson(const std::optional<double>& value) {
  return value && std::isfinite(*value) ? nlohmann::json(*value) : nlohmann::json();
}

StabilityMeasures Measure(const ClosedLoopCaseRun& run) {
  const ClosedLoopCase& c = run.spec;
  StabilityMeasures measures;
  // The step map is affine only for a fixed-step loop (and constant alpha); otherwise no radius.
  if (IsFixedStepIntegratorName(c.simulation.loop.name) && c.simulation.loop.step_size &&
      c.controller.gain.is_constant() && !c.simulation.sample_period) {
    const Vector z = Vector::Zero(3);
    const double radius = SpectralRadius(LoopStepJacobianByFiniteDifference(c, 0.0, z, 1.0));
    measures.spectral_radius = radius;
    measures.implied_growth_rate = std::log(radius) / *c.simulation.loop.step_size;
  }
  std::vector<double> x1(run.result.sample_count());
  for (std::size_t i = 0; i < x1.size(); ++i) x1[i] = run.result.states(static_cast<Eigen::Index>(i), 0);
  // At least three peaks, or no rate (a run that decays without oscillating).
  if (const auto growth =
          TryFitEnvelopeGrowth(run.result.time, x1, 0.5 * c.simulation.t_final, 3)) {
    measures.envelope_growth_rate = growth->rate;
  }
  const Matrix phi =
      PositionExampleClosedLoopMatrix(kDrag, c.predictor.horizon, c.controller.gain.final_alpha());
  measures.continuous_max_real_eigenvalue = lookahead::Eigenvalues(phi).real().maxCoeff();
  return measures;
}

// The horizon T* in [0.3, 1] where the spectral radius of the simulated loop's step map
// crosses 1 (the discrete counterpart of Prop. 2's 1 / (alpha - a)), by bisection to 1e-6;
// the first case's integrators and alpha. Empty when the radius is not defined (adaptive loop)
// or does not cross 1 in the bracket.
std::optional<double> DiscreteCriticalHorizon(ClosedLoopCase c) {
  if (!IsFixedStepIntegratorName(c.simulation.loop.name) || !c.simulation.loop.step_size ||
      !c.controller.gain.is_constant() || c.simulation.sample_period) {
    return std::nullopt;
  }
  auto radius_minus_one = [&](double T) {
    c.predictor.horizon = T;
    const Vector z = Vector::Zero(3);
    return SpectralRadius(LoopStepJacobianByFiniteDifference(c, 0.0, z, 1.0)) - 1.0;
  };
  double low = 0.3, high = 1.0;  // unstable at 0.3, stable at 1 for the paper's settings
  if (!(radius_minus_one(low) > 0.0) || !(radius_minus_one(high) < 0.0)) return std::nullopt;
  while (high - low > 1e-6) {
    const double middle = 0.5 * (low + high);
    (radius_minus_one(middle) > 0.0 ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

// The cases this run takes: the paper's, with the shared flags applied.
std::vector<ClosedLoopCase> Cases(const StudyOptions& options) {
  const double t_final = options.quick ? kQuickRun : kFullRun;
  auto plant = std::make_shared<const LtiPlant>(MakePositionWithDrag(kDrag, kRampSlope));
  auto target = std::make_shared<const ConstantReference>(Vector::Zero(1));
  std::vector<ClosedLoopCase> paper;
  for (double T : {1.0, 0.5, 0.53}) {
    ClosedLoopCase c;
    c.label = CaseLabel(T, 1.0);
    c.plant = plant;
    c.reference = target;
    c.predictor.horizon = T;
    c.simulation.t_final = t_final;
    c.error_window = {0.0, t_final};
    paper.push_back(c);
  }
  return ResolveCases(paper, options);
}

// Usage errors (a flag that no case can take) are found here, before anything is written.
void Validate(const StudyOptions& options) { ValidateStudyCases(Cases(options), options); }

int Run(const StudyOptions& options) {
  const std::vector<ClosedLoopCaseRun> runs = RunCases(options.study, Cases(options));

  JsonSummary summary(options.study, options.command_line);
  summary.root()["options"] = options.ToJson();
  summary.root()["envelope_method"] =
      "least-squares slope of ln|x1| at the local maxima of |x1| over t >= t_final / 2";
  summary.root()["spectral_radius_method"] =
      "central differences (step 1) of one loop step of z = (x1, x2, u) at z = 0, t = 0";
  const std::optional<double> critical = DiscreteCriticalHorizon(runs.front().spec);
  summary.root()["discrete_critical_horizon"] = OptionalJson(critical);
  summary.root()["continuous_critical_horizon"] =
      PositionExampleCriticalHorizon(kDrag, runs.front().spec.controller.gain.final_alpha());
  summary.root()["critical_horizon_method"] =
      "bisection to 1e-6 on spectral_radius(T) = 1 over T in [0.3, 1], first case's settings";
  std::printf("%-20s %16s %20s %20s %22s\n", "case", "spectral_radius", "implied_rate(1/s)",
              "envelope_rate(1/s)", "continuous_max_Re(1/s)");
  for (const ClosedLoopCaseRun& run : runs) {
    const StabilityMeasures m = Measure(run);
    nlohmann::json json = ClosedLoopCaseToJson(run);
    json["metrics"]["spectral_radius"] = OptionalJson(m.spectral_radius);
    json["metrics"]["implied_growth_rate"] = OptionalJson(m.implied_growth_rate);
    json["metrics"]["envelope_growth_rate"] = OptionalJson(m.envelope_growth_rate);
    json["metrics"]["continuous_max_real_eigenvalue"] = m.continuous_max_real_eigenvalue;
    summary.AddCase(json);
    std::printf("%-20s %16.10f %20.6g %20.6g %22.6g\n", run.spec.label.c_str(),
                m.spectral_radius.value_or(NAN), m.implied_growth_rate.value_or(NAN),
                m.envelope_growth_rate.value_or(NAN), m.continuous_max_real_eigenvalue);
  }
  std::printf(
      "stability boundary: simulated loop T* = %.6f, continuous (Prop. 2) T* = %g\n\n",
      critical.value_or(NAN),
      PositionExampleCriticalHorizon(kDrag, runs.front().spec.controller.gain.final_alpha()));
  PrintClosedLoopTable(options.study, runs);

  const std::vector<std::string> csv = WriteCaseCsvFiles(runs, options.out);
  Figure figure;
  figure.title = "Fig. 2: position control with drag (a = -1), ramp r t with r = 2";
  figure.x_label = "time t (s)";
  figure.y_label = "x1(t) = y(t) - r t (m)";
  for (const ClosedLoopCaseRun& run : runs) figure.series.push_back(OutputSeries(run, run.spec.label));
  figure.legend = LegendPosition::kBelow;
  RenderFigure(figure, options.out / "position_ramp");
  RenderFigure(TrackingErrorFigure("Position control, ramp target: tracking error |x1(t)|", runs),
               options.out / "position_ramp_error",
               WideFigureOptions());
  summary.root()["outputs"] = OutputFilesJson({"position_ramp", "position_ramp_error"}, csv);
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return RunStudy(argc, argv,
                  {"position_ramp",
                   "Paper Fig. 2: position control with drag (a = -1) tracking the ramp 2 t, "
                   "T = 1, 0.5, 0.53; spectral radius of the simulated discrete loop and the "
                   "fitted growth rate of the oscillation envelope.",
                   nullptr, Validate, StudySettingGroupsWithControllerVariants()},
                  Run);
}
