// Study integrator_comparison: how accurate are g and dg/du?
//
// Question: for each lookahead integrator, how fast do the prediction g(u) = h(xi(t + T)) and
// its Jacobian dg/du converge, what do they cost, how well do the derivative methods agree,
// and does the choice of lookahead integrator change the closed loop?
//
// Problems (all predicted from t = 0 over the horizon T = 0.5 for the accuracy part):
//   position    the position example with drag (Eq. 26), a = -1, ramp r = 2, x = (0.3, -0.7),
//               u = 1.5.
//   random_lti  MakeRandomStableLti(4, 2, seed) with x, u uniform in [-1, 1] drawn from
//               std::mt19937(seed + 1) (portable: raw 32-bit draws, no std distribution).
//   pendulum    the inverted pendulum (a = 1, b = 0.2) at x = (pi/6 + 0.1, 0.2), u = 0.5.
// Reference of every problem: reference-mp (Fehlberg 7(8) in cpp_bin_float_50) at rtol = atol =
// 1e-26, with its own uncertainty: the difference of its result and its check run at 100 times
// the tolerances, which must stay below 1e-20 at T in {0.15, 0.5, 2}. Cross-checks at those
// horizons: the double LTI closed form (PredictLti, block matrix exponential) against
// reference-mp to 1e-12 (the closed form's round-off), PredictLti against Eqs. 28-29 to 1e-12
// (position), and cvodes-bdf at rtol 1e-12, atol 1e-14 against reference-mp to 1e-9
// (pendulum). A failed check is said on stderr; the study still writes everything and exits 1.
// The accuracy part is one CompareLookaheads call per problem (analysis/lookahead_comparison.h);
// this file adds the problems, the reference checks, the closed loops, T*, figures and tables.
// Errors are relative in the max-norm: max_ij |A_ij - R_ij| / max_ij |R_ij| (R the reference,
// rounded to double from 50 digits: the errors are exact to ~1e-16 relative of R).
// Cost: wall time per Predict call (steady_clock; warm-up call first; a batch repeats the call
// until 12 ms have passed and at least 3 times; the median over 5 batches: 12 ms, not 20, keeps
// the study's run time with the two new schemes' 26 settings per problem), and the integrator's
// counters of one call: rhs_evals counts f only, sensitivity_rhs_evals the variational RHS
// (counted apart), jacobian_evals the df/dx, df/du evaluations.
// Settings: euler, rk4, odeint-rk4 with 5..5000 steps; cvodes-bdf, cvodes-adams with
// rtol = atol = 1e-3..1e-12; odeint-dopri5, odeint-rk78, odeint-bulirsch-stoer with
// rtol = atol = 1e-3..1e-14 (they reach 1e-15).
// Observed orders: least-squares slope of log(error) against log(h) over the asymptotic range:
// step counts N >= 10 (h <= T/10 = 0.05, so h ||df/dx|| <= 0.15 on these problems; coarser
// steps are pre-asymptotic), up to (excluding) the first point whose error is below the floor
// max(1e4 eps, 10 u_ref) or does not decrease: 1e4 eps because round-off accumulated over up to
// 5000 steps reaches ~1e3 eps, u_ref the reference's own uncertainty (below 1e-20, so the floor
// is 1e4 eps). At least 2 points, else the order is null.
// Agreement of the derivative methods at T in {0.15, 0.5, 2}: integrator (rk4 1000 steps;
// cvodes-bdf 1e-10), finite-difference (central differences of the rk4-1000 lookahead),
// analytic (LTI only), and the reference-mp reference as the judge; every pair, max relative
// difference max |A - B| / max(max |A|, max |B|) over the entries of dg/du.
// Tolerance proportionality (every problem): the errors of g and dg/du of cvodes-bdf and
// cvodes-adams at rtol = atol = 1e-4..1e-12, sensitivities under error control and without,
// and the log-log slope of error against rtol.
// Closed-loop effect: pendulum_sine at T = 0.15, alpha = 20 (Euler loop dt = 0.01, t_final 35,
// E = int_5^35 |r - x1| dt, r = pi/6 + (pi/8) sin t), previews t+T and t, with the lookahead
// integrators euler 100, rk4 100, cvodes-bdf 1e-8, odeint-dopri5, odeint-rk78 and
// odeint-bulirsch-stoer 1e-8 (atol 1e-10); and T* of
// the position example (a = -1, alpha = 1, Euler loop dt = 0.01) per lookahead integrator, the
// horizon where the spectral radius of the loop step z -> (I + dt J) z + c crosses 1.
//
// Run:    integrator_comparison [--out DIR] [--seed S] [--quick] [shared flags]
//         The shared flags --T, --alpha, --dt, --preview, --sensitivity, --loop-integrator and
//         --lookahead-integrator (with --lookahead-steps, --rtol, --atol) change the closed-loop
//         part only (--dt and the lookahead ones also T*); the accuracy part is fixed.
//         --quick: step counts {10, 20, 40, 80, 160}, tolerances {1e-4, 1e-8} (proportionality:
//         {1e-4, 1e-8, 1e-12}), 2 ms batches, closed loop to t = 7 (E over [5, 7]).
// Writes: summary.json (cases: problems, closed-loop runs, T*; root keys orders, work_precision,
//         sensitivity_agreement, tolerance_proportionality, tolerance_fits, reference_check,
//         stability_horizon), work_precision.csv, orders.csv, sensitivity_agreement.csv,
//         tolerance_proportionality.csv, stability_horizon.csv, one closed-loop time
//         series CSV per case, figures work_precision_g, work_precision_dgdu, convergence,
//         tolerance_convergence (PNG and SVG), and a short table on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/closed_loop_case.h"
#include "common/progress_reporter.h"
#include "common/study_options.h"
#include "lookahead/analysis/boundary_search.h"
#include "lookahead/analysis/closed_loop_jacobian.h"
#include "lookahead/analysis/lookahead_comparison.h"
#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/analysis/reference_mp_prediction.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/analysis/tolerance_proportionality.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_registry.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/reporting/lookahead_comparison_report.h"
#include "lookahead/reporting/tolerance_proportionality_report.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace {

using lookahead::IntegratorConfig;
using lookahead::Matrix;
using lookahead::Prediction;
using lookahead::Predictor;
using lookahead::PredictorConfig;
using lookahead::Vector;
using lookahead::WorkPrecisionRow;
using nlohmann::json;

constexpr char kStudy[] = "integrator_comparison";
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;
constexpr std::uint64_t kDefaultSeed = 20240501;

// The horizon of the accuracy part (work precision, orders).
constexpr double kAccuracyHorizon = 0.5;
// Horizons of the reference check and the agreement table.
const std::vector<double> kAgreementHorizons{0.15, 0.5, 2.0};
// The reference of every problem: reference-mp at rtol = atol = 1e-26. Its check run (100 times
// looser) differs from it by about the check's own error, ~1e-24; the bar for a
// reference's uncertainty is 1e-20.
constexpr double kReferenceTolerance = 1e-26;
constexpr double kReferenceUncertaintyLimit = 1e-20;
// The pendulum's double-precision cross-check: cvodes-bdf at rtol 1e-12, atol 1e-14.
constexpr double kCrossCheckRtol = 1e-12;
constexpr double kCrossCheckAtol = 1e-14;
// cvodes-bdf at 1e-12 carries a global error of a few times its tolerance (the flow over T <= 2
// is mildly unstable, growth e^{2} at most); 1e-9 leaves a factor ~100 for that.
// --reference-agreement overrides it (a tiny value exercises the failure path in a test).
double reference_agreement = 1e-9;
// PredictLti (block exponential, Pade, in double) against Eqs. 28-29 (scalar formulas) and
// against reference-mp: exact up to round-off; (e^{aT} - 1 - aT) / a^2 loses ~2 digits to
// cancellation at T = 0.15, hence ~1e4 eps.
constexpr double kClosedFormAgreement = 1e-12;
// Orders: first step count of the asymptotic range, and the round-off floor of the errors.
constexpr int kMinAsymptoticSteps = 10;
constexpr double kRoundOffFloor = 1e4 * kEps;
// An error must exceed the reference's uncertainty by this factor to enter an order fit.
constexpr double kReferenceUncertaintyFactor = 10.0;
// Errors below this are drawn at it on the log axes (an exact zero has no logarithm).
constexpr double kPlotFloor = 1e-16;

// ----- problems -----

struct Problem {
  std::string name;
  std::string description;
  std::shared_ptr<const lookahead::Plant> plant;
  Vector x;
  Vector u;
  bool is_lti = false;
  std::string reference_source;
  // reference-mp at kAgreementHorizons (which hold kAccuracyHorizon), with their uncertainties.
  lookahead::ReferenceMpHorizons reference;
  // Uncertainty of the reference's g and dg/du (relative max-norm) at kAccuracyHorizon.
  double uncertainty_g = 0.0;
  double uncertainty_dgdu = 0.0;
};

Prediction PredictOnce(const Problem& problem, double T, const IntegratorConfig& lookahead) {
  return lookahead::PredictOnce(*problem.plant, 0.0, problem.x, problem.u, T, lookahead);
}

IntegratorConfig FixedStep(const std::string& name, int steps) {
  return lookahead::FixedStepSetting(name, steps).config;
}

IntegratorConfig Adaptive(const std::string& name, double rtol, double atol) {
  return lookahead::ToleranceSetting(name, rtol, atol).config;
}

const IntegratorConfig kPendulumCrossCheck =
    Adaptive("cvodes-bdf", kCrossCheckRtol, kCrossCheckAtol);

// reference-mp at every agreement horizon, once per problem; the uncertainties at
// kAccuracyHorizon into the problem.
void ComputeReferences(std::vector<Problem>& problems) {
  for (Problem& p : problems) {
    p.reference = lookahead::PredictWithReferenceMpAt(*p.plant, 0.0, p.x, p.u, kAgreementHorizons,
                                                      kReferenceTolerance);
    for (std::size_t i = 0; i < kAgreementHorizons.size(); ++i) {
      if (kAgreementHorizons[i] != kAccuracyHorizon) continue;
      p.uncertainty_g = p.reference.predictions[i].uncertainty_g;
      p.uncertainty_dgdu = p.reference.predictions[i].uncertainty_dgdu;
    }
  }
}

// The reference of a problem: reference-mp, its predictions at the agreement horizons reused.
lookahead::ComparisonReference ReferenceOf(const Problem& problem) {
  const lookahead::LookaheadPoint point{problem.name, 0.0, problem.x, problem.u, kAccuracyHorizon};
  lookahead::ComparisonReference reference =
      lookahead::ReferenceMpReference(*problem.plant, point, problem.reference);
  reference.description = problem.reference_source;
  return reference;
}

// A uniform number in [-1, 1] from the raw 32-bit output (same on every standard library).
double UniformSigned(std::mt19937& rng) {
  return 2.0 * (static_cast<double>(rng()) / 4294967295.0) - 1.0;
}

std::vector<Problem> MakeProblems(unsigned seed) {
  std::vector<Problem> problems;
  {
    Problem p;
    p.name = "position";
    p.description = "position example with drag (Eq. 26), a = -1, r = 2";
    p.plant = std::make_shared<lookahead::LtiPlant>(lookahead::MakePositionWithDrag(-1.0, 2.0));
    p.x = Vector(2);
    p.x << 0.3, -0.7;
    p.u = Vector::Constant(1, 1.5);
    p.is_lti = true;
    p.reference_source = lookahead::ReferenceMpLabel(kReferenceTolerance) +
                         ", checked against PredictLti and Eqs. 28-29";
    problems.push_back(p);
  }
  {
    Problem p;
    p.name = "random_lti";
    p.description = "MakeRandomStableLti(4, 2, " + std::to_string(seed) + ")";
    p.plant = std::make_shared<lookahead::LtiPlant>(lookahead::MakeRandomStableLti(4, 2, seed));
    std::mt19937 rng(seed + 1u);
    p.x = Vector(4);
    for (int i = 0; i < 4; ++i) p.x(i) = UniformSigned(rng);
    p.u = Vector(2);
    for (int i = 0; i < 2; ++i) p.u(i) = UniformSigned(rng);
    p.is_lti = true;
    p.reference_source =
        lookahead::ReferenceMpLabel(kReferenceTolerance) + ", checked against PredictLti";
    problems.push_back(p);
  }
  {
    Problem p;
    p.name = "pendulum";
    p.description = "inverted pendulum, a = 1, b = 0.2";
    p.plant = std::make_shared<lookahead::InvertedPendulumPlant>(1.0, 0.2);
    p.x = Vector(2);
    p.x << kPi / 6.0 + 0.1, 0.2;
    p.u = Vector::Constant(1, 0.5);
    p.reference_source = lookahead::ReferenceMpLabel(kReferenceTolerance) +
                         ", checked against cvodes-bdf rtol=1e-12 atol=1e-14";
    problems.push_back(p);
  }
  return problems;
}

// ----- reference checks -----

struct ReferenceCheck {
  std::string problem;
  double T = 0.0;
  std::string compared;
  lookahead::PredictionDifference difference;
  double limit = 0.0;
  bool passed() const { return difference.max() <= limit; }
};

// The position example's block exponential against the scalar formulas of Eqs. 28-29.
ReferenceCheck CheckEquations28And29(const Problem& position, double T) {
  const auto& plant = static_cast<const lookahead::LtiPlant&>(*position.plant);
  const lookahead::LtiPrediction closed = lookahead::PredictLti(plant, position.x, position.u, T);
  const Prediction exact{closed.g, closed.dg_du, closed.dg_dx};
  const double a = -1.0;
  const double ramp = 2.0;
  Prediction eq28{Vector(1), Matrix(1, 1), Matrix(1, 2)};
  eq28.g(0) = lookahead::PositionExamplePrediction(a, T, ramp, position.x(0), position.x(1),
                                                   position.u(0));
  eq28.dg_du(0, 0) = lookahead::PositionExampleInputDerivative(a, T);
  // dg/dx of Eq. 28: (1, (e^{aT} - 1) / a).
  eq28.dg_dx << 1.0, std::expm1(a * T) / a;
  return {position.name, T, "PredictLti vs Eqs. 28-29",
          lookahead::DifferenceOfPredictions(exact, eq28), kClosedFormAgreement};
}

// Per problem and horizon: reference-mp's own uncertainty, and its agreement with the double
// closed form (LTI) or cvodes-bdf 1e-12 (pendulum); Eqs. 28-29 for the position example.
std::vector<ReferenceCheck> CheckReferences(const std::vector<Problem>& problems) {
  std::vector<ReferenceCheck> checks;
  for (const Problem& p : problems) {
    for (std::size_t i = 0; i < kAgreementHorizons.size(); ++i) {
      const double T = kAgreementHorizons[i];
      const lookahead::ReferenceMpPrediction& mp = p.reference.predictions[i];
      checks.push_back({p.name, T, "reference-mp vs its check run (tolerances x 100)",
                        {mp.uncertainty_g, mp.uncertainty_dgdu, mp.uncertainty_dgdx},
                        kReferenceUncertaintyLimit});
      if (p.is_lti) {
        const lookahead::LtiPrediction closed = lookahead::PredictLti(
            static_cast<const lookahead::LtiPlant&>(*p.plant), p.x, p.u, T);
        checks.push_back({p.name, T, "PredictLti (double) vs reference-mp",
                          lookahead::DifferenceOfPredictions(
                              {closed.g, closed.dg_du, closed.dg_dx}, mp.prediction),
                          kClosedFormAgreement});
      } else {
        checks.push_back({p.name, T, "cvodes-bdf (rtol 1e-12, atol 1e-14) vs reference-mp",
                          lookahead::DifferenceOfPredictions(
                              PredictOnce(p, T, kPendulumCrossCheck), mp.prediction),
                          reference_agreement});
      }
      if (p.name == "position") checks.push_back(CheckEquations28And29(p, T));
    }
  }
  return checks;
}

json ReferenceCheckToJson(const ReferenceCheck& c) {
  return {{"problem", c.problem},
          {"T", c.T},
          {"compared", c.compared},
          {"difference_g", c.difference.g},
          {"difference_dgdu", c.difference.dg_du},
          {"difference_dgdx", c.difference.dg_dx},
          {"limit", c.limit},
          {"passed", c.passed()}};
}

// ----- the comparison of every problem -----

// Every fixed-step scheme of the registry, in its order (a new one joins with its declared order).
const std::vector<std::string> kFixedStepNames = [] {
  std::vector<std::string> names;
  for (const lookahead::IntegratorEntry& entry : lookahead::IntegratorRegistry()) {
    if (entry.fixed_step) names.push_back(entry.name);
  }
  return names;
}();
const std::vector<std::string> kAdaptiveNames{"cvodes-bdf", "cvodes-adams", "odeint-dopri5",
                                              "odeint-rk78", "odeint-bulirsch-stoer"};

// The tightest tolerance of a scheme in the work-precision rows: CVODES to 1e-12, the odeint
// schemes to 1e-14 (their errors reach 1e-15 there).
int TightestToleranceExponent(const std::string& name) {
  return name.rfind("cvodes", 0) == 0 ? 12 : 14;
}

std::vector<lookahead::ComparisonSetting> MakeSettings(bool quick) {
  const std::vector<int> steps = quick ? std::vector<int>{10, 20, 40, 80, 160}
                                       : std::vector<int>{5, 10, 15, 20, 30, 50, 100, 200, 500,
                                                          1000, 2000, 5000};
  std::vector<lookahead::ComparisonSetting> settings;
  for (const std::string& name : kFixedStepNames) {
    for (int n : steps) settings.push_back(lookahead::FixedStepSetting(name, n));
  }
  for (const std::string& name : kAdaptiveNames) {
    std::vector<double> tolerances;
    if (quick) {
      tolerances = {1e-4, 1e-8};
    } else {
      for (int e = 3; e <= TightestToleranceExponent(name); ++e) {
        tolerances.push_back(std::pow(10.0, -e));
      }
    }
    for (double tol : tolerances) settings.push_back(lookahead::ToleranceSetting(name, tol));
  }
  return settings;
}

// All rows of all problems, in problem order.
struct Accuracy {
  std::vector<Prediction> references;  // per problem, at kAccuracyHorizon
  std::vector<WorkPrecisionRow> measurements;
  std::vector<lookahead::OrderRow> orders;
  std::vector<lookahead::AgreementRow> agreement;
  lookahead::ToleranceProportionality proportionality;  // every problem's rows and fits
};

// The CVODES tolerance-proportionality rows of one problem against its reference.
void AddProportionality(const Problem& p, const Prediction& reference, bool quick,
                        lookahead::ToleranceProportionality& all) {
  lookahead::ToleranceProportionalitySpec spec;
  if (quick) spec.rtols = {1e-4, 1e-8, 1e-12};
  const lookahead::LookaheadPoint point{p.name, 0.0, p.x, p.u, kAccuracyHorizon};
  lookahead::ToleranceProportionality one =
      lookahead::MeasureToleranceProportionality(*p.plant, point, reference, spec);
  for (auto& row : one.rows) all.rows.push_back(std::move(row));
  for (auto& fit : one.fits) all.fits.push_back(std::move(fit));
}

Accuracy CompareAll(const std::vector<Problem>& problems, bool quick) {
  lookahead::LookaheadComparisonConfig config;
  config.settings = MakeSettings(quick);
  config.batch_seconds = quick ? 0.002 : 0.012;
  config.min_asymptotic_steps = kMinAsymptoticSteps;
  config.round_off_floor = kRoundOffFloor;
  config.reference_uncertainty_factor = kReferenceUncertaintyFactor;
  config.agreement_horizons = kAgreementHorizons;
  lookahead::ProgressReporter progress(
      kStudy, "evaluations", static_cast<long long>(config.settings.size() * problems.size()));
  config.on_setting_measured = [&progress] { progress.Advance(); };
  Accuracy all;
  for (const Problem& p : problems) {
    config.agreement_methods = lookahead::DefaultAgreementMethods(*p.plant);
    lookahead::LookaheadPoint point{p.name, 0.0, p.x, p.u, kAccuracyHorizon};
    lookahead::LookaheadComparison c =
        lookahead::CompareLookaheads(*p.plant, point, ReferenceOf(p), config);
    all.references.push_back(c.reference);
    for (auto& row : c.work_precision) all.measurements.push_back(std::move(row));
    for (auto& row : c.orders) all.orders.push_back(std::move(row));
    for (auto& row : c.agreement) all.agreement.push_back(std::move(row));
    AddProportionality(p, c.reference, quick, all.proportionality);
  }
  return all;
}

// ----- T* of the position example per lookahead integrator -----

// Spectral radius of the Euler loop step M = I + dt J of the position example's closed loop
// z = (x, u), J = [[A, B], [-alpha (dg/du)^{-1} dg/dx, -alpha I]] from the library's
// ClosedLoopJacobian, dg/dx and dg/du from the Predictor (the loop is LTI: the Jacobians do not
// depend on the point; linearised at z = 0).
// With lookahead == nullopt, J is the closed form Phi_T (LtiClosedLoopMatrix).
double LoopSpectralRadius(const lookahead::LtiPlant& plant,
                          const std::optional<IntegratorConfig>& lookahead, double T,
                          double alpha, double dt) {
  const int n = plant.state_dimension();
  const int k = plant.input_dimension();
  Matrix J;
  if (lookahead) {
    PredictorConfig config;
    config.horizon = T;
    config.lookahead = *lookahead;
    Predictor predictor(plant, config);
    J = lookahead::ClosedLoopJacobian(predictor, {Vector::Zero(n), Vector::Zero(k)}, alpha);
  } else {
    J = lookahead::LtiClosedLoopMatrix(plant, T, alpha);
  }
  const Matrix M = Matrix::Identity(n + k, n + k) + dt * J;
  return lookahead::SpectralRadius(M);
}

struct HorizonRow {
  std::string lookahead;
  std::optional<double> T_star;
  double rho_low = 0.0;
  double rho_high = 0.0;
};

// The root of rho(I + dt J(T)) - 1 over [0.3, 1.0] (unstable below, stable above; one
// crossing assumed there, checked at the ends only), by the library's boundary search (TOMS 748)
// to a bracket of 1e-9.
HorizonRow CriticalHorizon(const lookahead::LtiPlant& plant,
                           const std::optional<IntegratorConfig>& lookahead, double alpha,
                           double dt) {
  HorizonRow row;
  row.lookahead = lookahead ? lookahead::DescribeIntegrator(*lookahead) : "analytic (Phi_T)";
  constexpr double kLow = 0.3, kHigh = 1.0;
  row.rho_low = LoopSpectralRadius(plant, lookahead, kLow, alpha, dt);
  row.rho_high = LoopSpectralRadius(plant, lookahead, kHigh, alpha, dt);
  if (!(row.rho_low > 1.0 && row.rho_high < 1.0)) return row;
  lookahead::BoundarySearchOptions options;
  options.absolute_tolerance = 1e-9;
  const std::vector<lookahead::Crossing> crossings = lookahead::FindCrossingsFromSamples(
      [&](double T) { return LoopSpectralRadius(plant, lookahead, T, alpha, dt) - 1.0; },
      {kLow, kHigh}, {row.rho_low - 1.0, row.rho_high - 1.0}, options);
  if (crossings.size() == 1) row.T_star = crossings.front().location;
  return row;
}

// ----- figures -----

std::vector<double> Floor(std::vector<double> values) {
  for (double& v : values) {
    if (v < kPlotFloor) v = kPlotFloor;
  }
  return values;
}

std::vector<const WorkPrecisionRow*> Select(const std::vector<WorkPrecisionRow>& all,
                                       const std::string& problem, const std::string& name) {
  std::vector<const WorkPrecisionRow*> rows;
  for (const WorkPrecisionRow& m : all) {
    if (m.problem == problem && m.setting.config.name == name) rows.push_back(&m);
  }
  return rows;
}

std::vector<std::string> AllIntegratorNames() {
  std::vector<std::string> names = kFixedStepNames;
  names.insert(names.end(), kAdaptiveNames.begin(), kAdaptiveNames.end());
  return names;
}

// The odeint schemes dashed (odeint-rk4 is the same scheme as rk4: both stay visible).
std::string StyleOf(const std::string& name) {
  return name.rfind("odeint-", 0) == 0 ? "dashed" : "linespoints";
}

// A dotted grey horizontal line at the reference's uncertainty over [x0, x1] (nothing when it
// is below the axis, 1e-16: reference-mp's is below 1e-20, so no panel has a reference floor).
void AddUncertaintyLine(const Problem& problem, bool sensitivity, double x0, double x1,
                        lookahead::Figure& panel) {
  const double level = sensitivity ? problem.uncertainty_dgdu : problem.uncertainty_g;
  if (!(level > kPlotFloor)) return;
  lookahead::Series line;
  line.label = "";  // explained in the figure title; keeps the legends of all panels alike
  line.style = "dotted";
  line.color = "#555555";
  line.line_width = 1.5;
  line.x = {x0, x1};
  line.y = {level, level};
  panel.series.push_back(line);
}

// Error axes of all panels alike: [1e-16, the next power of ten above the largest error].
lookahead::AxisRange ErrorRange(const std::vector<WorkPrecisionRow>& all) {
  double largest = kPlotFloor;
  for (const WorkPrecisionRow& m : all) largest = std::max({largest, m.error_g, m.error_dgdu});
  return {kPlotFloor, std::pow(10.0, std::ceil(std::log10(largest) + 1e-9))};
}

void RenderWorkPrecision(const std::vector<WorkPrecisionRow>& all, const std::vector<Problem>& problems,
                         bool sensitivity, const std::filesystem::path& stem) {
  lookahead::MultiPanelFigure figure;
  figure.title = std::string("Work precision of ") + (sensitivity ? "dg/du" : "g") +
                 " (T = 0.5; reference reference-mp, uncertainty < 1e-20; errors below "
                 "1e-16 drawn at 1e-16)";
  figure.columns = static_cast<int>(problems.size());
  for (const Problem& problem : problems) {
    lookahead::Figure panel;
    panel.title = problem.name;
    panel.x_label = "wall time per evaluation (s)";
    panel.y_label = std::string("relative max-norm error of ") + (sensitivity ? "dg/du" : "g");
    panel.log_x = true;
    panel.log_y = true;
    panel.y_range = ErrorRange(all);
    panel.legend = lookahead::LegendPosition::kBelow;
    for (const std::string& name : AllIntegratorNames()) {
      lookahead::Series s;
      s.label = name;
      s.style = StyleOf(name);
      for (const WorkPrecisionRow* m : Select(all, problem.name, name)) {
        s.x.push_back(m->seconds_per_eval);
        s.y.push_back(sensitivity ? m->error_dgdu : m->error_g);
      }
      s.y = Floor(s.y);
      if (!s.x.empty()) panel.series.push_back(s);
    }
    double x0 = std::numeric_limits<double>::infinity(), x1 = 0.0;
    for (const lookahead::Series& s : panel.series) {
      x0 = std::min(x0, *std::min_element(s.x.begin(), s.x.end()));
      x1 = std::max(x1, *std::max_element(s.x.begin(), s.x.end()));
    }
    if (!panel.series.empty()) AddUncertaintyLine(problem, sensitivity, x0, x1, panel);
    figure.panels.push_back(panel);
  }
  lookahead::RenderOptions options;
  options.width = 1650;
  options.height = 650;
  options.font_size = 12;
  lookahead::RenderFigure(figure, stem, options);
}

// Error against step count (fixed-step) or tolerance (adaptive), one panel per problem and
// quantity: rows g and dg/du, columns the problems.
void RenderConvergence(const std::vector<WorkPrecisionRow>& all, const std::vector<Problem>& problems,
                       bool adaptive, const std::filesystem::path& stem) {
  lookahead::MultiPanelFigure figure;
  figure.title = adaptive ? "Error against tolerance rtol = atol (T = 0.5; dotted: error = tol; "
                            "reference reference-mp, uncertainty < 1e-20)"
                          : "Convergence of the fixed-step lookahead (T = 0.5; errors below "
                            "1e-16 drawn at 1e-16; reference reference-mp, uncertainty < 1e-20)";
  figure.columns = static_cast<int>(problems.size());
  for (bool sensitivity : {false, true}) {
    for (const Problem& problem : problems) {
      lookahead::Figure panel;
      panel.title = problem.name + ": " + (sensitivity ? "dg/du" : "g");
      panel.x_label = adaptive ? "tolerance rtol = atol" : "steps N per lookahead";
      panel.y_label = "relative max-norm error";
      panel.log_x = true;
      panel.log_y = true;
      panel.y_range = ErrorRange(all);
      panel.legend = lookahead::LegendPosition::kBelow;
      for (const std::string& name : adaptive ? kAdaptiveNames : kFixedStepNames) {
        lookahead::Series s;
        s.label = name;
        s.style = StyleOf(name);
        for (const WorkPrecisionRow* m : Select(all, problem.name, name)) {
          s.x.push_back(adaptive ? *m->setting.tolerance
                                 : static_cast<double>(*m->setting.step_count));
          s.y.push_back(sensitivity ? m->error_dgdu : m->error_g);
        }
        s.y = Floor(s.y);
        if (!s.x.empty()) panel.series.push_back(s);
      }
      if (adaptive && !panel.series.empty()) {
        lookahead::Series diagonal;
        diagonal.label = "error = tol";
        diagonal.style = "dotted";
        diagonal.color = "#777777";
        diagonal.line_width = 1.5;
        diagonal.x = panel.series.front().x;
        diagonal.y = panel.series.front().x;
        panel.series.push_back(diagonal);
      }
      if (!panel.series.empty()) {
        const std::vector<double>& x = panel.series.front().x;
        AddUncertaintyLine(problem, sensitivity, *std::min_element(x.begin(), x.end()),
                           *std::max_element(x.begin(), x.end()), panel);
      }
      figure.panels.push_back(panel);
    }
  }
  lookahead::RenderOptions options;
  options.width = 1650;
  options.height = 1100;
  options.font_size = 12;
  lookahead::RenderFigure(figure, stem, options);
}

// ----- the study -----

// "euler 100" / "cvodes-bdf 1e-08".
std::string ShortDescription(const IntegratorConfig& config) {
  if (lookahead::IsFixedStepIntegratorName(config.name)) {
    return config.step_size ? config.name + " h=" + lookahead::FormatNumber(*config.step_size)
                            : config.name + " " + std::to_string(config.step_count.value_or(100));
  }
  char tolerance[32];
  std::snprintf(tolerance, sizeof tolerance, "%.0e", config.rtol);
  return config.name + " " + tolerance;
}

// File name of a closed-loop series: closed_loop_<preview>_<lookahead>.csv.
std::string ClosedLoopFileName(const lookahead::ClosedLoopCase& c) {
  std::string name =
      "closed_loop_" +
      std::string(c.controller.preview == lookahead::ControllerConfig::ReferencePreview::kAhead
                      ? "preview_t+T_"
                      : "preview_t_") +
      ShortDescription(c.predictor.lookahead) + ".csv";
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

lookahead::ClosedLoopCase PendulumSineCase(const IntegratorConfig& lookahead_config,
                                           lookahead::ControllerConfig::ReferencePreview preview,
                                           bool quick, const lookahead::StudyOptions& options) {
  lookahead::ClosedLoopCase c;
  c.plant = std::make_shared<lookahead::InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<lookahead::SinusoidReference>(
      Vector::Constant(1, kPi / 6.0), Vector::Constant(1, kPi / 8.0), 1.0);
  c.predictor.horizon = 0.15;
  c.controller.gain = lookahead::GainSchedule(20.0);
  c.controller.preview = preview;
  c.simulation.t_final = quick ? 7.0 : 35.0;
  c.error_window = {5.0, c.simulation.t_final};
  c.predictor.lookahead = lookahead_config;
  c = lookahead::ApplyStudyOptions(c, options);
  // Short label for the table: preview and lookahead (T, alpha, loop are in params).
  c.label = lookahead::ReferencePreviewName(c.controller.preview) + " | " +
            ShortDescription(c.predictor.lookahead);
  return c;
}

std::vector<IntegratorConfig> ClosedLoopLookaheads(const lookahead::StudyOptions& options) {
  std::vector<IntegratorConfig> configs{
      FixedStep("euler", 100),         FixedStep("rk4", 100),
      Adaptive("cvodes-bdf", 1e-8, 1e-10), Adaptive("odeint-dopri5", 1e-8, 1e-10),
      Adaptive("odeint-rk78", 1e-8, 1e-10), Adaptive("odeint-bulirsch-stoer", 1e-8, 1e-10)};
  if (options.Has("lookahead_integrator")) {
    const std::string& name = *options.Text("lookahead_integrator");
    configs = {lookahead::IsFixedStepIntegratorName(name) ? FixedStep(name, 100)
                                                          : Adaptive(name, 1e-8, 1e-10)};
  }
  // --lookahead-steps, --rtol, --atol.
  for (IntegratorConfig& c : configs) c = options.LookaheadIntegratorConfig(c);
  return configs;
}

// The summary's root keys of the accuracy part and one case per problem.
void AddAccuracy(const std::vector<Problem>& problems, const Accuracy& accuracy,
                 lookahead::JsonSummary& summary) {
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const Problem& p = problems[i];
    const Prediction& reference = accuracy.references[i];
    summary.AddCase({{"label", "problem " + p.name},
                     {"params",
                      {{"problem", p.name},
                       {"plant", p.description},
                       {"x", lookahead::VectorToJson(p.x)},
                       {"u", lookahead::VectorToJson(p.u)},
                       {"T", kAccuracyHorizon},
                       {"reference", p.reference_source}}},
                     {"metrics",
                      {{"g", lookahead::VectorToJson(reference.g)},
                       {"dg_du", lookahead::MatrixToJson(reference.dg_du)},
                       {"dg_dx", lookahead::MatrixToJson(reference.dg_dx)},
                       {"reference_uncertainty_g", p.uncertainty_g},
                       {"reference_uncertainty_dgdu", p.uncertainty_dgdu}}}});
  }
  json& root = summary.root();
  root["work_precision"] = json::array();
  for (const WorkPrecisionRow& m : accuracy.measurements) {
    root["work_precision"].push_back(lookahead::WorkPrecisionRowToJson(m));
  }
  root["orders"] = json::array();
  for (const lookahead::OrderRow& f : accuracy.orders) {
    root["orders"].push_back(lookahead::OrderRowToJson(f));
  }
  root["orders_rule"] =
      "least-squares slope of log(error) vs log(h = T/N) over N >= 10, stopping before the "
      "first error below max(1e4 eps, 10 x the reference's uncertainty) or not below the "
      "previous one; null with fewer than 2 points. order_with_next_term: p of the least-squares "
      "fit of log|e| = log|C| + p log h + log(1 + d h) over the same points (the next term of "
      "the error expansion, d = next_term_coefficient in 1/s, taken out); null with fewer than "
      "4 points";
  root["sensitivity_agreement"] = json::array();
  for (const lookahead::AgreementRow& r : accuracy.agreement) {
    root["sensitivity_agreement"].push_back(lookahead::AgreementRowToJson(r));
  }
  root["tolerance_proportionality"] = json::array();
  for (const lookahead::ToleranceRow& r : accuracy.proportionality.rows) {
    root["tolerance_proportionality"].push_back(lookahead::ToleranceRowToJson(r));
  }
  root["tolerance_fits"] = json::array();
  for (const lookahead::ToleranceFit& f : accuracy.proportionality.fits) {
    root["tolerance_fits"].push_back(lookahead::ToleranceFitToJson(f));
  }
  root["tolerance_fits_rule"] =
      "least-squares slope of log(error) vs log(rtol), atol = rtol, over every rtol with a "
      "positive error; 1 means an error proportional to the tolerance";
}

// Closed-loop effect: pendulum_sine per preview and lookahead integrator.
std::vector<lookahead::ClosedLoopCaseRun> RunClosedLoops(
    const std::vector<IntegratorConfig>& lookaheads, const lookahead::StudyOptions& options) {
  std::vector<lookahead::ControllerConfig::ReferencePreview> previews{
      lookahead::ControllerConfig::ReferencePreview::kAhead,
      lookahead::ControllerConfig::ReferencePreview::kCurrent};
  if (options.Has("preview")) previews = {lookahead::ParseReferencePreview(*options.Text("preview"))};
  std::vector<lookahead::ClosedLoopCaseRun> runs;
  lookahead::ProgressReporter progress(
      kStudy, "closed loops", static_cast<long long>(lookaheads.size() * previews.size()));
  for (auto preview : previews) {
    for (const IntegratorConfig& la : lookaheads) {
      runs.push_back(
          lookahead::RunClosedLoopCase(PendulumSineCase(la, preview, options.quick, options)));
      progress.Advance();
    }
  }
  return runs;
}

constexpr double kHorizonDrag = -1.0;
constexpr double kHorizonAlpha = 1.0;

// T* of the position example per lookahead integrator (Euler loop), first the closed form.
std::vector<HorizonRow> StabilityHorizons(const std::vector<IntegratorConfig>& lookaheads,
                                          double dt) {
  const lookahead::LtiPlant position = lookahead::MakePositionWithDrag(kHorizonDrag, 2.0);
  std::vector<HorizonRow> horizons;
  horizons.push_back(CriticalHorizon(position, std::nullopt, kHorizonAlpha, dt));
  for (const IntegratorConfig& la : lookaheads) {
    horizons.push_back(CriticalHorizon(position, la, kHorizonAlpha, dt));
  }
  return horizons;
}

void AddStabilityHorizons(const std::vector<HorizonRow>& horizons, double dt,
                          lookahead::JsonSummary& summary,
                          lookahead::CsvTable& horizons_csv) {
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  json horizons_json = json::array();
  for (const HorizonRow& h : horizons) {
    const json row = {{"lookahead", h.lookahead},
                      {"T_star", h.T_star ? json(*h.T_star) : json()},
                      {"rho_at_0.3", h.rho_low},
                      {"rho_at_1.0", h.rho_high}};
    horizons_json.push_back(row);
    summary.AddCase({{"label", "T* position, lookahead " + h.lookahead},
                     {"params",
                      {{"plant", "position example a = -1"},
                       {"alpha", kHorizonAlpha},
                       {"loop_integrator", "euler"},
                       {"dt", dt},
                       {"lookahead", h.lookahead},
                       {"bracket", {0.3, 1.0}}}},
                     {"metrics", row}});
    horizons_csv.AddMixedRow({h.lookahead, h.T_star.value_or(kNan), h.rho_low, h.rho_high});
  }
  summary.root()["stability_horizon"] = horizons_json;
  summary.root()["stability_horizon_note"] =
      "T* where the spectral radius of the Euler loop step I + dt J crosses 1 (TOMS 748 over "
      "[0.3, 1.0], to 1e-9); continuous-time boundary 1 / (alpha - a) = " +
      lookahead::FormatNumber(
          lookahead::PositionExampleCriticalHorizon(kHorizonDrag, kHorizonAlpha));
}

std::string FormatOrder(const std::optional<double>& order) {
  if (!order) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", *order);
  return text;
}

void PrintAccuracy(unsigned seed, const Accuracy& accuracy) {
  std::printf("%s (seed %u, T = %g; relative max-norm errors)\n", kStudy, seed, kAccuracyHorizon);
  std::printf("%-11s %-14s %-12s %11s %11s %11s %8s %8s\n", "problem", "integrator", "setting",
              "error_g", "error_dgdu", "s/eval", "f evals", "sens");
  for (const WorkPrecisionRow& m : accuracy.measurements) {
    std::printf("%-11s %-14s %-12s %11.3e %11.3e %11.3e %8lld %8lld\n", m.problem.c_str(),
                m.setting.config.name.c_str(), m.setting.label.c_str(), m.error_g, m.error_dgdu,
                m.seconds_per_eval, static_cast<long long>(m.statistics.rhs_evaluations),
                static_cast<long long>(m.statistics.sensitivity_rhs_evaluations));
  }
  std::printf("\nObserved orders (expected: euler 1, rk4 4): slope, and p of e = C h^p (1 + d h)\n");
  for (const lookahead::OrderRow& f : accuracy.orders) {
    std::printf("%-11s %-11s %-6s %7s %7s (%zu points)\n", f.problem.c_str(),
                f.integrator.c_str(), f.quantity.c_str(), FormatOrder(f.order).c_str(),
                FormatOrder(f.order_with_next_term).c_str(), f.step_counts.size());
  }
  std::printf("\nTolerance proportionality: slope of log error vs log rtol (1 = proportional)\n");
  for (const lookahead::ToleranceFit& f : accuracy.proportionality.fits) {
    std::printf("%-11s %-13s %-22s %-6s %7.3f (%d points)\n", f.problem.c_str(),
                f.integrator.c_str(),
                f.sensitivity_error_control ? "sensitivities in norm" : "state alone in norm",
                f.quantity.c_str(), f.slope.value_or(std::nan("")), f.points);
  }
  std::printf("\nAgreement of dg/du (max relative difference)\n");
  for (const lookahead::AgreementRow& r : accuracy.agreement) {
    std::printf("%-11s T=%-5g %-36s %-36s %10.2e\n", r.problem.c_str(), r.T, r.method_a.c_str(),
                r.method_b.c_str(), r.difference);
  }
  std::printf("\n");
}

void PrintClosedLoopAndHorizons(const std::vector<lookahead::ClosedLoopCaseRun>& runs,
                                const std::vector<HorizonRow>& horizons, double dt) {
  const lookahead::ClosedLoopCase& first = runs.front().spec;
  lookahead::PrintClosedLoopTable(
      "Closed loop pendulum_sine, T = " + lookahead::FormatNumber(first.predictor.horizon) +
          ", alpha = " + lookahead::FormatNumber(first.controller.gain.final_alpha()) + ", loop " +
          lookahead::DescribeIntegrator(first.simulation.loop) +
          " (case: preview | lookahead; the paper reports E = 1.056 over [5, 35] for T = 0.15, "
          "alpha = 20 with preview t+T, euler 100)",
      runs);
  std::printf("\nT* of the position example (a = -1, alpha = 1, Euler loop dt = %g; "
              "continuous: 0.5)\n", dt);
  for (const HorizonRow& h : horizons) {
    if (h.T_star) {
      std::printf("%-40s %.6f\n", h.lookahead.c_str(), *h.T_star);
    } else {
      std::printf("%-40s not bracketed (rho(0.3) = %g, rho(1) = %g)\n", h.lookahead.c_str(),
                  h.rho_low, h.rho_high);
    }
  }
}

// The references' own uncertainties and cross-checks, one line each.
void PrintReferenceChecks(const std::vector<ReferenceCheck>& checks) {
  std::printf("References (reference-mp %.0e) and their checks (relative max-norm g / dg/du / "
              "dg/dx)\n", kReferenceTolerance);
  for (const ReferenceCheck& c : checks) {
    std::printf("%-11s T=%-5g %-52s %9.2e %9.2e %9.2e (limit %.0e)%s\n", c.problem.c_str(), c.T,
                c.compared.c_str(), c.difference.g, c.difference.dg_du, c.difference.dg_dx,
                c.limit, c.passed() ? "" : " FAILED");
  }
  std::printf("\n");
}

// One line on stderr per failed reference check; true when all passed.
bool ReportReferenceChecks(const std::vector<ReferenceCheck>& checks) {
  bool ok = true;
  for (const ReferenceCheck& c : checks) {
    if (c.passed()) continue;
    ok = false;
    std::fprintf(stderr,
                 "%s: references disagree for %s at T = %g (%s): differences g %.3e, dg/du "
                 "%.3e, dg/dx %.3e > %.0e\n",
                 kStudy, c.problem.c_str(), c.T, c.compared.c_str(), c.difference.g,
                 c.difference.dg_du, c.difference.dg_dx, c.limit);
  }
  return ok;
}

void AddHeader(const lookahead::StudyOptions& options, unsigned seed,
               lookahead::JsonSummary& summary) {
  summary.root()["options"] = options.ToJson();
  summary.root()["seed"] = seed;
  summary.root()["accuracy_horizon"] = kAccuracyHorizon;
  summary.root()["error_norm"] =
      "relative max-norm: max_ij |A_ij - R_ij| / max_ij |R_ij| against the reference R";
  summary.root()["rhs_evals_note"] =
      "rhs_evals counts evaluations of f only; sensitivity_rhs_evals (variational RHS) and "
      "jacobian_evals are counted apart; all for one Predict call";
}

int Run(const lookahead::StudyOptions& options) {
  const unsigned seed = static_cast<unsigned>(options.seed.value_or(kDefaultSeed));
  lookahead::JsonSummary summary(kStudy, options.command_line);
  AddHeader(options, seed, summary);

  // Problems, the checks of their references, and the comparison against them.
  std::vector<Problem> problems = MakeProblems(seed);
  ComputeReferences(problems);
  const std::vector<ReferenceCheck> checks = CheckReferences(problems);
  json checks_json = json::array();
  bool references_ok = true;
  for (const ReferenceCheck& c : checks) {
    references_ok = references_ok && c.passed();
    checks_json.push_back(ReferenceCheckToJson(c));
  }
  summary.root()["reference_check"] = checks_json;
  summary.root()["references_agree"] = references_ok;
  const Accuracy accuracy = CompareAll(problems, options.quick);
  AddAccuracy(problems, accuracy, summary);
  lookahead::WorkPrecisionTable(accuracy.measurements).WriteCsv(options.out / "work_precision.csv");
  lookahead::OrdersTable(accuracy.orders).WriteCsv(options.out / "orders.csv");
  lookahead::AgreementTable(accuracy.agreement)
      .WriteCsv(options.out / "sensitivity_agreement.csv");
  lookahead::ToleranceProportionalityTable(accuracy.proportionality.rows)
      .WriteCsv(options.out / "tolerance_proportionality.csv");

  // Closed-loop effect and T* per lookahead integrator.
  const std::vector<IntegratorConfig> lookaheads = ClosedLoopLookaheads(options);
  const std::vector<lookahead::ClosedLoopCaseRun> runs = RunClosedLoops(lookaheads, options);
  for (const auto& run : runs) {
    summary.AddCase(lookahead::ClosedLoopCaseToJson(run));
    lookahead::WriteClosedLoopCaseCsv(run, options.out / ClosedLoopFileName(run.spec));
  }
  const double dt = options.Number("dt").value_or(0.01);
  const std::vector<HorizonRow> horizons = StabilityHorizons(lookaheads, dt);
  lookahead::CsvTable horizons_csv({"lookahead", "T_star", "rho_at_0.3", "rho_at_1.0"});
  AddStabilityHorizons(horizons, dt, summary, horizons_csv);
  horizons_csv.WriteCsv(options.out / "stability_horizon.csv");

  // Figures, summary, tables.
  const std::vector<WorkPrecisionRow>& all = accuracy.measurements;
  RenderWorkPrecision(all, problems, false, options.out / "work_precision_g");
  RenderWorkPrecision(all, problems, true, options.out / "work_precision_dgdu");
  RenderConvergence(all, problems, false, options.out / "convergence");
  RenderConvergence(all, problems, true, options.out / "tolerance_convergence");
  summary.Write(options.out / "summary.json");
  PrintReferenceChecks(checks);
  PrintAccuracy(seed, accuracy);
  PrintClosedLoopAndHorizons(runs, horizons, dt);
  return ReportReferenceChecks(checks) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  lookahead::StudyDescription description;
  description.name = kStudy;
  description.takes_seed = true;
  description.summary =
      "How accurate are g and dg/du? Error against a reference-mp reference (50 digits, own "
      "uncertainty below 1e-20; position example, random 4-state LTI, pendulum) for every "
      "lookahead integrator, work precision, observed orders, CVODES tolerance proportionality, "
      "agreement of the derivative methods, and the closed-loop effect (pendulum_sine E, "
      "position-example T*). The shared flags change the closed-loop "
      "part only; --seed picks the random LTI plant. Writes summary.json, CSV tables and "
      "work-precision / convergence figures.";
  description.add_flags = [](CLI::App& app) {
    app.add_option("--reference-agreement", reference_agreement,
                   "required agreement of the cvodes-bdf 1e-12 cross-check with the reference-mp "
                   "pendulum reference (relative max-norm, > 0); the study fails (exit 1) beyond "
                   "it")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
  };
  description.validate = [](const lookahead::StudyOptions& options) {
    if (options.seed && *options.seed > std::numeric_limits<unsigned>::max()) {
      lookahead::ThrowInvalidArgument("integrator_comparison", "--seed",
                                      std::to_string(*options.seed), "<= 4294967295");
    }
    // The closed-loop cases exactly as Run builds them, checked before anything is written.
    std::vector<lookahead::ClosedLoopCase> cases;
    for (auto preview : {lookahead::ControllerConfig::ReferencePreview::kAhead,
                         lookahead::ControllerConfig::ReferencePreview::kCurrent}) {
      for (const IntegratorConfig& la : ClosedLoopLookaheads(options)) {
        cases.push_back(PendulumSineCase(la, preview, options.quick, options));
      }
    }
    lookahead::ValidateCasesForFlags(cases, options);
  };
  return lookahead::RunStudy(argc, argv, description, Run);
}
