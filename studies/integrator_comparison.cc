// Study integrator_comparison (SPEC "Beyond the paper", item 2): how accurate are g and dg/du?
//
// Question: for each lookahead integrator, how fast do the prediction g(u) = h(xi(t + T)) and
// its Jacobian dg/du converge, what do they cost, how well do the derivative methods agree,
// and does the choice of lookahead integrator change the closed loop?
//
// Problems (all predicted from t = 0 over the horizon T = 0.5 for the accuracy part):
//   position    the position example with drag (Eq. 26), a = -1, ramp r = 2, x = (0.3, -0.7),
//               u = 1.5; reference: the LTI closed form (block matrix exponential, PredictLti),
//               cross-checked against Eqs. 28-29 (must agree to 1e-12 relative).
//   random_lti  MakeRandomStableLti(4, 2, seed) with x, u uniform in [-1, 1] drawn from
//               std::mt19937(seed + 1) (portable: raw 32-bit draws, no std distribution);
//               reference: PredictLti.
//   pendulum    the inverted pendulum (a = 1, b = 0.2) at x = (pi/6 + 0.1, 0.2), u = 0.5;
//               reference: cvodes-bdf at rtol 1e-12, atol 1e-14, cross-checked against
//               odeint-dopri5 at the same tolerances at T in {0.15, 0.5, 2}: the two must agree
//               to 1e-9 (relative max-norm of g, dg/du and dg/dx), else the study says so on
//               stderr, still writes everything and exits 1.
// Errors are relative in the max-norm: max_ij |A_ij - R_ij| / max_ij |R_ij| (R the reference).
// Cost: wall time per Predict call (steady_clock; warm-up call first; a batch repeats the call
// until 20 ms have passed and at least 3 times; the median over 5 batches), and the integrator's
// counters of one call: rhs_evals counts f only, sensitivity_rhs_evals the variational RHS
// (counted apart), jacobian_evals the df/dx, df/du evaluations.
// Settings: euler, rk4, odeint-rk4 with 5..5000 steps (dense at 10..30, where the pendulum's
// rk4 error meets its reference's uncertainty); cvodes-bdf, cvodes-adams, odeint-dopri5
// with rtol = atol = 1e-3..1e-12.
// Observed orders: least-squares slope of log(error) against log(h) over the asymptotic range:
// step counts N >= 10 (h <= T/10 = 0.05, so h ||df/dx|| <= 0.15 on these problems; coarser
// steps are pre-asymptotic), up to (excluding) the first point whose error is below the floor
// max(1e4 eps, 10 u_ref) or does not decrease: 1e4 eps because round-off accumulated over up to
// 5000 steps reaches ~1e3 eps, u_ref the reference's own uncertainty (pendulum: the
// cvodes-bdf/odeint-dopri5 difference at T = 0.5, ~1e-11 for dg/du; LTI: 0). At least 2
// points, else the order is null.
// Agreement of the derivative methods at T in {0.15, 0.5, 2}: integrator (rk4 1000 steps;
// cvodes-bdf 1e-10), finite-difference (central differences of the rk4-1000 lookahead),
// analytic (LTI only), and for the pendulum the cvodes-bdf 1e-12 reference; every pair, max
// relative difference max |A - B| / max(max |A|, max |B|) over the entries of dg/du.
// Closed-loop effect: pendulum_sine at T = 0.15, alpha = 20 (Euler loop dt = 0.01, t_final 35,
// E = int_5^35 |r - x1| dt, r = pi/6 + (pi/8) sin t), previews t+T and t, with the lookahead
// integrators euler 100, rk4 100, cvodes-bdf 1e-8, odeint-dopri5 1e-8 (atol 1e-10); and T* of
// the position example (a = -1, alpha = 1, Euler loop dt = 0.01) per lookahead integrator, the
// horizon where the spectral radius of the loop step z -> (I + dt J) z + c crosses 1.
//
// Run:    integrator_comparison [--out DIR] [--seed S] [--quick] [shared flags]
//         The shared flags --T, --alpha, --dt, --preview, --sensitivity, --loop-integrator and
//         --lookahead-integrator (with --lookahead-steps, --rtol, --atol) change the closed-loop
//         part only (--dt and the lookahead ones also T*); the accuracy part is fixed.
//         --quick: step counts {10, 20, 40, 80, 160}, tolerances {1e-4, 1e-8}, 2 ms batches,
//         closed loop to t = 7 (E over [5, 7]).
// Writes: summary.json (cases: problems, closed-loop runs, T*; root keys orders, work_precision,
//         sensitivity_agreement, reference_check, stability_horizon), work_precision.csv,
//         orders.csv, sensitivity_agreement.csv, stability_horizon.csv, one closed-loop time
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

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "common/closed_loop_case.h"
#include "common/closed_loop_case.h"
#include "common/progress_reporter.h"
#include "common/study_options.h"
#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace {

using lookahead::IntegratorConfig;
using lookahead::Matrix;
using lookahead::Prediction;
using lookahead::Predictor;
using lookahead::PredictorConfig;
using lookahead::Vector;
using nlohmann::json;

constexpr char kStudy[] = "integrator_comparison";
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;
constexpr std::uint64_t kDefaultSeed = 20240501;

// The horizon of the accuracy part (work precision, orders).
constexpr double kAccuracyHorizon = 0.5;
// Horizons of the reference check and the agreement table.
const std::vector<double> kAgreementHorizons{0.15, 0.5, 2.0};
// The pendulum reference (cvodes-bdf) and its cross-check (odeint-dopri5).
constexpr double kReferenceRtol = 1e-12;
constexpr double kReferenceAtol = 1e-14;
// Both references carry a global error of a few times their tolerance 1e-12 (the flow over
// T <= 2 is mildly unstable, growth e^{2} at most); 1e-9 leaves a factor ~100 for that.
// --reference-agreement overrides it (a tiny value exercises the failure path in a test).
double reference_agreement = 1e-9;
// PredictLti (block exponential, Pade) against Eqs. 28-29 (scalar formulas): both exact up to
// round-off; (e^{aT} - 1 - aT) / a^2 loses ~2 digits to cancellation at T = 0.15, hence ~1e4 eps.
constexpr double kClosedFormAgreement = 1e-12;
// Orders: first step count of the asymptotic range, and the round-off floor of the errors.
constexpr int kMinAsymptoticSteps = 10;
constexpr double kRoundOffFloor = 1e4 * kEps;
// An error must exceed the reference's uncertainty by this factor to enter an order fit.
constexpr double kReferenceUncertaintyFactor = 10.0;
// Errors below this are drawn at it on the log axes (an exact zero has no logarithm).
constexpr double kPlotFloor = 1e-16;

// ----- relative max-norm errors -----

// max_ij |value - reference| / max_ij |reference| (absolute when the reference is zero).
double RelativeMaxNormError(const Matrix& value, const Matrix& reference) {
  const double scale = reference.cwiseAbs().maxCoeff();
  const double difference = (value - reference).cwiseAbs().maxCoeff();
  return scale > 0.0 ? difference / scale : difference;
}

// Symmetric: max |a - b| / max(max |a|, max |b|).
double RelativeMaxNormDifference(const Matrix& a, const Matrix& b) {
  const double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  const double difference = (a - b).cwiseAbs().maxCoeff();
  return scale > 0.0 ? difference / scale : difference;
}

json Number(double value) { return std::isfinite(value) ? json(value) : json(); }

// ----- problems -----

struct Problem {
  std::string name;
  std::string description;
  std::shared_ptr<const lookahead::Plant> plant;
  Vector x;
  Vector u;
  bool is_lti = false;
  std::string reference_source;
  Prediction reference;  // at kAccuracyHorizon
  // Uncertainty of the reference's g and dg/du (relative max-norm) at kAccuracyHorizon.
  double uncertainty_g = 0.0;
  double uncertainty_dgdu = 0.0;
};

// g, dg/du, dg/dx of one Predictor call (copied out of the predictor's buffers).
Prediction PredictOnce(const Problem& problem, double T, const IntegratorConfig& lookahead,
                       const std::string& method = "integrator") {
  PredictorConfig config;
  config.horizon = T;
  config.lookahead = lookahead;
  config.derivative_method = method;
  Predictor predictor(*problem.plant, config);
  return predictor.Predict(0.0, problem.x, problem.u, true);
}

Prediction LtiReference(const Problem& problem, double T) {
  const auto& plant = static_cast<const lookahead::LtiPlant&>(*problem.plant);
  const lookahead::LtiPrediction exact = lookahead::PredictLti(plant, problem.x, problem.u, T);
  return {exact.g, exact.dg_du, exact.dg_dx};
}

IntegratorConfig FixedStep(const std::string& name, int steps) {
  IntegratorConfig config;
  config.name = name;
  config.step_count = steps;
  return config;
}

IntegratorConfig Adaptive(const std::string& name, double rtol, double atol) {
  IntegratorConfig config;
  config.name = name;
  config.rtol = rtol;
  config.atol = atol;
  return config;
}

Prediction PendulumReference(const Problem& problem, double T) {
  return PredictOnce(problem, T, Adaptive("cvodes-bdf", kReferenceRtol, kReferenceAtol));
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
    p.reference_source = "closed form (PredictLti), checked against Eqs. 28-29";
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
    p.reference_source = "closed form (PredictLti)";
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
    p.reference_source = "cvodes-bdf rtol=1e-12 atol=1e-14, checked against odeint-dopri5";
    problems.push_back(p);
  }
  return problems;
}

// ----- reference checks -----

struct ReferenceCheck {
  std::string problem;
  double T = 0.0;
  std::string compared;
  double difference_g = 0.0;
  double difference_dgdu = 0.0;
  double difference_dgdx = 0.0;
  double limit = 0.0;
  bool passed() const {
    return std::max({difference_g, difference_dgdu, difference_dgdx}) <= limit;
  }
};

std::vector<ReferenceCheck> CheckReferences(const std::vector<Problem>& problems) {
  std::vector<ReferenceCheck> checks;
  const Problem& position = problems[0];
  const Problem& pendulum = problems[2];
  for (double T : kAgreementHorizons) {
    // Position: the block exponential against the scalar formulas of Eqs. 28-29.
    const Prediction exact = LtiReference(position, T);
    const double a = -1.0;
    const double ramp = 2.0;
    Matrix g_eq28(1, 1), dgdu_eq29(1, 1);
    g_eq28(0, 0) = lookahead::PositionExamplePrediction(a, T, ramp, position.x(0), position.x(1),
                                                        position.u(0));
    dgdu_eq29(0, 0) = lookahead::PositionExampleInputDerivative(a, T);
    // dg/dx of Eq. 28: (1, (e^{aT} - 1) / a).
    Matrix dgdx_eq28(1, 2);
    dgdx_eq28 << 1.0, std::expm1(a * T) / a;
    checks.push_back({position.name, T, "PredictLti vs Eqs. 28-29",
                      RelativeMaxNormDifference(exact.g, g_eq28),
                      RelativeMaxNormDifference(exact.dg_du, dgdu_eq29),
                      RelativeMaxNormDifference(exact.dg_dx, dgdx_eq28), kClosedFormAgreement});
    // Pendulum: cvodes-bdf against odeint-dopri5, both at 1e-12.
    const Prediction bdf = PendulumReference(pendulum, T);
    const Prediction dopri =
        PredictOnce(pendulum, T, Adaptive("odeint-dopri5", kReferenceRtol, kReferenceAtol));
    checks.push_back({pendulum.name, T, "cvodes-bdf vs odeint-dopri5 (rtol 1e-12, atol 1e-14)",
                      RelativeMaxNormDifference(bdf.g, dopri.g),
                      RelativeMaxNormDifference(bdf.dg_du, dopri.dg_du),
                      RelativeMaxNormDifference(bdf.dg_dx, dopri.dg_dx), reference_agreement});
  }
  return checks;
}

// ----- work precision -----

struct Setting {
  IntegratorConfig config;
  std::optional<int> step_count;
  std::optional<double> tolerance;
  std::string label;  // "100 steps" / "tol=1e-08"
};

struct Measurement {
  std::string problem;
  Setting setting;
  double error_g = 0.0;
  double error_dgdu = 0.0;
  double error_dgdx = 0.0;
  double seconds_per_eval = 0.0;
  lookahead::IntegratorStatistics statistics;  // of one evaluation
};

// Median over 5 batches of the wall time per Predict call; a batch repeats the call until
// batch_seconds have passed and at least 3 times. One warm-up call first.
double SecondsPerEvaluation(Predictor& predictor, const Problem& problem, double batch_seconds) {
  using Clock = std::chrono::steady_clock;
  predictor.Predict(0.0, problem.x, problem.u, false);
  std::vector<double> batches;
  for (int batch = 0; batch < 5; ++batch) {
    const auto start = Clock::now();
    long reps = 0;
    double elapsed = 0.0;
    do {
      predictor.Predict(0.0, problem.x, problem.u, false);
      ++reps;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (reps < 3 || elapsed < batch_seconds);
    batches.push_back(elapsed / static_cast<double>(reps));
  }
  std::sort(batches.begin(), batches.end());
  return batches[2];
}

Measurement Measure(const Problem& problem, const Setting& setting, double batch_seconds) {
  PredictorConfig config;
  config.horizon = kAccuracyHorizon;
  config.lookahead = setting.config;
  Predictor predictor(*problem.plant, config);
  Measurement m;
  m.problem = problem.name;
  m.setting = setting;
  predictor.ResetLookaheadStatistics();
  const Prediction& p = predictor.Predict(0.0, problem.x, problem.u, true);
  m.statistics = predictor.lookahead_statistics();
  m.error_g = RelativeMaxNormError(p.g, problem.reference.g);
  m.error_dgdu = RelativeMaxNormError(p.dg_du, problem.reference.dg_du);
  m.error_dgdx = RelativeMaxNormError(p.dg_dx, problem.reference.dg_dx);
  m.seconds_per_eval = SecondsPerEvaluation(predictor, problem, batch_seconds);
  return m;
}

const std::vector<std::string> kFixedStepNames{"euler", "rk4", "odeint-rk4"};
const std::vector<std::string> kAdaptiveNames{"cvodes-bdf", "cvodes-adams", "odeint-dopri5"};

std::vector<Setting> MakeSettings(bool quick) {
  const std::vector<int> steps = quick ? std::vector<int>{10, 20, 40, 80, 160}
                                       : std::vector<int>{5, 10, 15, 20, 30, 50, 100, 200, 500,
                                                          1000, 2000, 5000};
  std::vector<double> tolerances;
  if (quick) {
    tolerances = {1e-4, 1e-8};
  } else {
    for (int e = 3; e <= 12; ++e) tolerances.push_back(std::pow(10.0, -e));
  }
  std::vector<Setting> settings;
  for (const std::string& name : kFixedStepNames) {
    for (int n : steps) {
      settings.push_back({FixedStep(name, n), n, std::nullopt, std::to_string(n) + " steps"});
    }
  }
  for (const std::string& name : kAdaptiveNames) {
    for (double tol : tolerances) {
      settings.push_back({Adaptive(name, tol, tol), std::nullopt, tol,
                          "tol=" + lookahead::FormatNumber(tol)});
    }
  }
  return settings;
}

json MeasurementToJson(const Measurement& m) {
  return {{"problem", m.problem},
          {"integrator", m.setting.config.name},
          {"setting", m.setting.label},
          {"step_count", m.setting.step_count ? json(*m.setting.step_count) : json()},
          {"tolerance", m.setting.tolerance ? json(*m.setting.tolerance) : json()},
          {"error_g", Number(m.error_g)},
          {"error_dgdu", Number(m.error_dgdu)},
          {"error_dgdx", Number(m.error_dgdx)},
          {"seconds_per_eval", Number(m.seconds_per_eval)},
          {"rhs_evals", m.statistics.rhs_evaluations},
          {"sensitivity_rhs_evals", m.statistics.sensitivity_rhs_evaluations},
          {"jacobian_evals", m.statistics.jacobian_evaluations},
          {"steps", m.statistics.steps},
          {"rejected_steps", m.statistics.rejected_steps}};
}

// ----- observed orders -----

struct OrderFit {
  std::string problem;
  std::string integrator;
  std::string quantity;  // "g" or "dg/du"
  int expected = 0;
  std::optional<double> order;
  std::vector<int> step_counts;  // the points used
  double floor = 0.0;            // errors below it were not used
};

// Least-squares slope of log(error) against log(h = T / N) over the asymptotic range (see the
// file header): N >= kMinAsymptoticSteps, stopping before the first error below the floor
// max(kRoundOffFloor, 10 u_ref) or not below the previous one.
OrderFit FitOrder(const std::vector<const Measurement*>& rows, const Problem& problem,
                  bool sensitivity) {
  OrderFit fit;
  fit.floor = std::max(kRoundOffFloor,
                       kReferenceUncertaintyFactor *
                           (sensitivity ? problem.uncertainty_dgdu : problem.uncertainty_g));
  std::vector<double> log_h, log_e;
  double previous = std::numeric_limits<double>::infinity();
  for (const Measurement* m : rows) {
    const int n = *m->setting.step_count;
    const double error = sensitivity ? m->error_dgdu : m->error_g;
    if (n < kMinAsymptoticSteps) {
      previous = error;
      continue;
    }
    if (!(error >= fit.floor) || !(error < previous)) break;
    previous = error;
    log_h.push_back(std::log(kAccuracyHorizon / n));
    log_e.push_back(std::log(error));
    fit.step_counts.push_back(n);
  }
  if (log_h.size() >= 2) {
    const double count = static_cast<double>(log_h.size());
    double mean_x = 0.0, mean_y = 0.0;
    for (std::size_t i = 0; i < log_h.size(); ++i) {
      mean_x += log_h[i] / count;
      mean_y += log_e[i] / count;
    }
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < log_h.size(); ++i) {
      sxy += (log_h[i] - mean_x) * (log_e[i] - mean_y);
      sxx += (log_h[i] - mean_x) * (log_h[i] - mean_x);
    }
    fit.order = sxy / sxx;
  }
  return fit;
}

// ----- agreement of the derivative methods -----

struct AgreementRow {
  std::string problem;
  double T;
  std::string method_a;
  std::string method_b;
  double difference;
};

std::vector<AgreementRow> Agreement(const std::vector<Problem>& problems) {
  std::vector<AgreementRow> rows;
  const IntegratorConfig rk4 = FixedStep("rk4", 1000);
  const IntegratorConfig bdf = Adaptive("cvodes-bdf", 1e-10, 1e-10);
  for (const Problem& problem : problems) {
    for (double T : kAgreementHorizons) {
      std::vector<std::pair<std::string, Matrix>> methods;
      methods.emplace_back("integrator (rk4 1000 steps)", PredictOnce(problem, T, rk4).dg_du);
      methods.emplace_back("integrator (cvodes-bdf 1e-10)", PredictOnce(problem, T, bdf).dg_du);
      methods.emplace_back("finite-difference (rk4 1000 steps)",
                           PredictOnce(problem, T, rk4, "finite-difference").dg_du);
      if (problem.is_lti) {
        methods.emplace_back("analytic", PredictOnce(problem, T, rk4, "analytic").dg_du);
      } else {
        methods.emplace_back("reference (cvodes-bdf 1e-12)", PendulumReference(problem, T).dg_du);
      }
      for (std::size_t i = 0; i < methods.size(); ++i) {
        for (std::size_t j = i + 1; j < methods.size(); ++j) {
          rows.push_back({problem.name, T, methods[i].first, methods[j].first,
                          RelativeMaxNormDifference(methods[i].second, methods[j].second)});
        }
      }
    }
  }
  return rows;
}

// ----- T* of the position example per lookahead integrator -----

// Spectral radius of the Euler loop step M = I + dt J of the position example's closed loop
// z = (x, u), J = [[A, B], [-alpha (dg/du)^{-1} dg/dx, -alpha I]], with dg/dx and dg/du from the
// Predictor (the loop is LTI: the Jacobians do not depend on the point; predicted at z = 0).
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
    const Prediction& p = predictor.Predict(0.0, Vector::Zero(n), Vector::Zero(k), true);
    J = Matrix::Zero(n + k, n + k);
    J.topLeftCorner(n, n) = plant.A();
    J.topRightCorner(n, k) = plant.B();
    J.bottomLeftCorner(k, n) = -alpha * p.dg_du.partialPivLu().solve(p.dg_dx);
    J.bottomRightCorner(k, k) = -alpha * Matrix::Identity(k, k);
  } else {
    J = lookahead::LtiClosedLoopMatrix(plant, T, alpha);
  }
  const Matrix M = Matrix::Identity(n + k, n + k) + dt * J;
  return M.eigenvalues().cwiseAbs().maxCoeff();
}

struct HorizonRow {
  std::string lookahead;
  std::optional<double> T_star;
  double rho_low = 0.0;
  double rho_high = 0.0;
};

// Bisection on T over [0.3, 1.0] for rho(I + dt J(T)) = 1 (unstable below, stable above; one
// crossing assumed there, checked at the ends only), to |interval| < 1e-9.
// Later this can use the stability-boundary search of analysis/boundary_search.
HorizonRow CriticalHorizon(const lookahead::LtiPlant& plant,
                           const std::optional<IntegratorConfig>& lookahead, double alpha,
                           double dt) {
  HorizonRow row;
  row.lookahead = lookahead ? lookahead::DescribeIntegrator(*lookahead) : "analytic (Phi_T)";
  double low = 0.3, high = 1.0;
  row.rho_low = LoopSpectralRadius(plant, lookahead, low, alpha, dt);
  row.rho_high = LoopSpectralRadius(plant, lookahead, high, alpha, dt);
  if (!(row.rho_low > 1.0 && row.rho_high < 1.0)) return row;
  while (high - low > 1e-9) {
    const double mid = 0.5 * (low + high);
    (LoopSpectralRadius(plant, lookahead, mid, alpha, dt) > 1.0 ? low : high) = mid;
  }
  row.T_star = 0.5 * (low + high);
  return row;
}

// ----- figures -----

std::vector<double> Floor(std::vector<double> values) {
  for (double& v : values) {
    if (v < kPlotFloor) v = kPlotFloor;
  }
  return values;
}

std::vector<const Measurement*> Select(const std::vector<Measurement>& all,
                                       const std::string& problem, const std::string& name) {
  std::vector<const Measurement*> rows;
  for (const Measurement& m : all) {
    if (m.problem == problem && m.setting.config.name == name) rows.push_back(&m);
  }
  return rows;
}

std::vector<std::string> AllIntegratorNames() {
  std::vector<std::string> names = kFixedStepNames;
  names.insert(names.end(), kAdaptiveNames.begin(), kAdaptiveNames.end());
  return names;
}

// odeint-rk4 is the same scheme as rk4: dashed with points so that both stay visible.
std::string StyleOf(const std::string& name) {
  return name == "odeint-rk4" || name == "odeint-dopri5" ? "dashed" : "linespoints";
}

// A dotted grey horizontal line at the reference's uncertainty over [x0, x1] (nothing when the
// reference is exact to round-off).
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
lookahead::AxisRange ErrorRange(const std::vector<Measurement>& all) {
  double largest = kPlotFloor;
  for (const Measurement& m : all) largest = std::max({largest, m.error_g, m.error_dgdu});
  return {kPlotFloor, std::pow(10.0, std::ceil(std::log10(largest) + 1e-9))};
}

void RenderWorkPrecision(const std::vector<Measurement>& all, const std::vector<Problem>& problems,
                         bool sensitivity, const std::filesystem::path& stem) {
  lookahead::MultiPanelFigure figure;
  figure.title = std::string("Work precision of ") + (sensitivity ? "dg/du" : "g") +
                 " (T = 0.5; errors below 1e-16 drawn at 1e-16; "
                 "dotted: the pendulum reference's uncertainty)";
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
      for (const Measurement* m : Select(all, problem.name, name)) {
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
void RenderConvergence(const std::vector<Measurement>& all, const std::vector<Problem>& problems,
                       bool adaptive, const std::filesystem::path& stem) {
  lookahead::MultiPanelFigure figure;
  figure.title = adaptive ? "Error against tolerance rtol = atol (T = 0.5; dotted: error = tol "
                            "and the pendulum reference's uncertainty)"
                          : "Convergence of the fixed-step lookahead (T = 0.5; errors below "
                            "1e-16 drawn at 1e-16; dotted: the pendulum reference's uncertainty)";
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
        for (const Measurement* m : Select(all, problem.name, name)) {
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
  std::string name = "closed_loop_" +
                     std::string(c.preview == lookahead::ControllerConfig::ReferencePreview::kAhead
                                     ? "preview_t+T_"
                                     : "preview_t_") +
                     ShortDescription(c.lookahead) + ".csv";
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
  c.T = 0.15;
  c.gain = lookahead::GainSchedule(20.0);
  c.preview = preview;
  c.t_final = quick ? 7.0 : 35.0;
  c.error_window = {5.0, c.t_final};
  c.lookahead = lookahead_config;
  c = lookahead::ApplyStudyOptions(c, options);
  // Short label for the table: preview and lookahead (T, alpha, loop are in params).
  c.label = lookahead::ReferencePreviewName(c.preview) + " | " + ShortDescription(c.lookahead);
  return c;
}

std::vector<IntegratorConfig> ClosedLoopLookaheads(const lookahead::StudyOptions& options) {
  std::vector<IntegratorConfig> configs{FixedStep("euler", 100), FixedStep("rk4", 100),
                                        Adaptive("cvodes-bdf", 1e-8, 1e-10),
                                        Adaptive("odeint-dopri5", 1e-8, 1e-10)};
  if (options.lookahead_integrator) {
    const std::string& name = *options.lookahead_integrator;
    configs = {lookahead::IsFixedStepIntegratorName(name) ? FixedStep(name, 100)
                                                          : Adaptive(name, 1e-8, 1e-10)};
  }
  // --lookahead-steps, --rtol, --atol.
  for (IntegratorConfig& c : configs) c = options.LookaheadIntegratorConfig(c);
  return configs;
}

int Run(const lookahead::StudyOptions& options) {
  const std::uint64_t seed64 = options.seed.value_or(kDefaultSeed);
  const unsigned seed = static_cast<unsigned>(seed64);
  const bool quick = options.quick;
  const double batch_seconds = quick ? 0.002 : 0.020;
  lookahead::JsonSummary summary(kStudy, options.command_line);
  summary.root()["options"] = options.ToJson();
  summary.root()["seed"] = seed;
  summary.root()["accuracy_horizon"] = kAccuracyHorizon;
  summary.root()["error_norm"] =
      "relative max-norm: max_ij |A_ij - R_ij| / max_ij |R_ij| against the reference R";
  summary.root()["rhs_evals_note"] =
      "rhs_evals counts evaluations of f only; sensitivity_rhs_evals (variational RHS) and "
      "jacobian_evals are counted apart; all for one Predict call";

  // Problems and references.
  std::vector<Problem> problems = MakeProblems(seed);
  for (Problem& p : problems) {
    p.reference = p.is_lti ? LtiReference(p, kAccuracyHorizon)
                           : PendulumReference(p, kAccuracyHorizon);
  }
  const std::vector<ReferenceCheck> checks = CheckReferences(problems);
  for (const ReferenceCheck& c : checks) {
    if (c.problem == "pendulum" && c.T == kAccuracyHorizon) {
      problems[2].uncertainty_g = c.difference_g;
      problems[2].uncertainty_dgdu = c.difference_dgdu;
    }
  }
  bool references_ok = true;
  json checks_json = json::array();
  for (const ReferenceCheck& c : checks) {
    references_ok = references_ok && c.passed();
    checks_json.push_back({{"problem", c.problem},
                           {"T", c.T},
                           {"compared", c.compared},
                           {"difference_g", c.difference_g},
                           {"difference_dgdu", c.difference_dgdu},
                           {"difference_dgdx", c.difference_dgdx},
                           {"limit", c.limit},
                           {"passed", c.passed()}});
  }
  summary.root()["reference_check"] = checks_json;
  summary.root()["references_agree"] = references_ok;
  for (const Problem& p : problems) {
    summary.AddCase({{"label", "problem " + p.name},
                     {"params",
                      {{"problem", p.name},
                       {"plant", p.description},
                       {"x", lookahead::VectorToJson(p.x)},
                       {"u", lookahead::VectorToJson(p.u)},
                       {"T", kAccuracyHorizon},
                       {"reference", p.reference_source}}},
                     {"metrics",
                      {{"g", lookahead::VectorToJson(p.reference.g)},
                       {"dg_du", lookahead::MatrixToJson(p.reference.dg_du)},
                       {"dg_dx", lookahead::MatrixToJson(p.reference.dg_dx)},
                       {"reference_uncertainty_g", p.uncertainty_g},
                       {"reference_uncertainty_dgdu", p.uncertainty_dgdu}}}});
  }

  // Work precision.
  const std::vector<Setting> settings = MakeSettings(quick);
  std::vector<Measurement> measurements;
  {
    lookahead::ProgressReporter progress(kStudy, "evaluations",
                                         static_cast<long long>(settings.size() * problems.size()));
    for (const Problem& p : problems) {
      for (const Setting& s : settings) {
        measurements.push_back(Measure(p, s, batch_seconds));
        progress.Advance();
      }
    }
  }
  json wp = json::array();
  lookahead::CsvTable wp_csv({"problem", "integrator", "setting", "step_count", "tolerance",
                              "error_g", "error_dgdu", "error_dgdx", "seconds_per_eval",
                              "rhs_evals", "sensitivity_rhs_evals", "jacobian_evals", "steps"});
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  for (const Measurement& m : measurements) {
    wp.push_back(MeasurementToJson(m));
    wp_csv.AddMixedRow({m.problem, m.setting.config.name, m.setting.label,
                        m.setting.step_count ? double(*m.setting.step_count) : kNan,
                        m.setting.tolerance.value_or(kNan), m.error_g, m.error_dgdu,
                        m.error_dgdx, m.seconds_per_eval,
                        double(m.statistics.rhs_evaluations),
                        double(m.statistics.sensitivity_rhs_evaluations),
                        double(m.statistics.jacobian_evaluations), double(m.statistics.steps)});
  }
  summary.root()["work_precision"] = wp;
  wp_csv.WriteCsv(options.out / "work_precision.csv");

  // Orders.
  std::vector<OrderFit> orders;
  for (const Problem& p : problems) {
    for (const std::string& name : kFixedStepNames) {
      for (bool sensitivity : {false, true}) {
        OrderFit fit = FitOrder(Select(measurements, p.name, name), p, sensitivity);
        fit.problem = p.name;
        fit.integrator = name;
        fit.quantity = sensitivity ? "dg/du" : "g";
        fit.expected = name == "euler" ? 1 : 4;
        orders.push_back(fit);
      }
    }
  }
  json orders_json = json::array();
  lookahead::CsvTable orders_csv(
      {"problem", "integrator", "quantity", "observed_order", "expected_order", "points"});
  for (const OrderFit& f : orders) {
    orders_json.push_back({{"problem", f.problem},
                           {"integrator", f.integrator},
                           {"quantity", f.quantity},
                           {"order", f.order ? json(*f.order) : json()},
                           {"expected_order", f.expected},
                           {"step_counts_used", f.step_counts},
                           {"error_floor", f.floor}});
    orders_csv.AddMixedRow({f.problem, f.integrator, f.quantity, f.order.value_or(kNan),
                            double(f.expected), double(f.step_counts.size())});
  }
  summary.root()["orders"] = orders_json;
  summary.root()["orders_rule"] =
      "least-squares slope of log(error) vs log(h = T/N) over N >= 10, stopping before the "
      "first error below max(1e4 eps, 10 x the reference's uncertainty) or not below the "
      "previous one; null with fewer than 2 points";
  orders_csv.WriteCsv(options.out / "orders.csv");

  // Agreement of the derivative methods.
  const std::vector<AgreementRow> agreement = Agreement(problems);
  json agreement_json = json::array();
  lookahead::CsvTable agreement_csv({"problem", "T", "method_a", "method_b", "max_rel_diff"});
  for (const AgreementRow& r : agreement) {
    agreement_json.push_back({{"problem", r.problem},
                              {"T", r.T},
                              {"method_a", r.method_a},
                              {"method_b", r.method_b},
                              {"max_rel_diff_dgdu", r.difference}});
    agreement_csv.AddMixedRow({r.problem, r.T, r.method_a, r.method_b, r.difference});
  }
  summary.root()["sensitivity_agreement"] = agreement_json;
  agreement_csv.WriteCsv(options.out / "sensitivity_agreement.csv");

  // Closed-loop effect: pendulum_sine per lookahead integrator and preview.
  std::vector<lookahead::ClosedLoopCaseRun> runs;
  const std::vector<IntegratorConfig> lookaheads = ClosedLoopLookaheads(options);
  std::vector<lookahead::ControllerConfig::ReferencePreview> previews{
      lookahead::ControllerConfig::ReferencePreview::kAhead,
      lookahead::ControllerConfig::ReferencePreview::kCurrent};
  if (options.preview) previews = {lookahead::ParseReferencePreview(*options.preview)};
  {
    lookahead::ProgressReporter progress(
        kStudy, "closed loops", static_cast<long long>(lookaheads.size() * previews.size()));
    for (auto preview : previews) {
      for (const IntegratorConfig& la : lookaheads) {
        runs.push_back(lookahead::RunClosedLoopCase(PendulumSineCase(la, preview, quick, options)));
        progress.Advance();
      }
    }
  }
  for (const auto& run : runs) {
    summary.AddCase(lookahead::ClosedLoopCaseToJson(run));
    lookahead::WriteClosedLoopCaseCsv(run, options.out / ClosedLoopFileName(run.spec));
  }

  // T* of the position example per lookahead integrator (Euler loop).
  const double a = -1.0;
  const double alpha = 1.0;
  const double dt = options.dt.value_or(0.01);
  const lookahead::LtiPlant position = lookahead::MakePositionWithDrag(a, 2.0);
  std::vector<HorizonRow> horizons;
  horizons.push_back(CriticalHorizon(position, std::nullopt, alpha, dt));
  for (const IntegratorConfig& la : lookaheads) {
    horizons.push_back(CriticalHorizon(position, la, alpha, dt));
  }
  json horizons_json = json::array();
  lookahead::CsvTable horizons_csv({"lookahead", "T_star", "rho_at_0.3", "rho_at_1.0"});
  for (const HorizonRow& h : horizons) {
    const json row = {{"lookahead", h.lookahead},
                      {"T_star", h.T_star ? json(*h.T_star) : json()},
                      {"rho_at_0.3", h.rho_low},
                      {"rho_at_1.0", h.rho_high}};
    horizons_json.push_back(row);
    summary.AddCase({{"label", "T* position, lookahead " + h.lookahead},
                     {"params",
                      {{"plant", "position example a = -1"},
                       {"alpha", alpha},
                       {"loop_integrator", "euler"},
                       {"dt", dt},
                       {"lookahead", h.lookahead},
                       {"bracket", {0.3, 1.0}}}},
                     {"metrics", row}});
    horizons_csv.AddMixedRow({h.lookahead, h.T_star.value_or(kNan), h.rho_low, h.rho_high});
  }
  summary.root()["stability_horizon"] = horizons_json;
  summary.root()["stability_horizon_note"] =
      "T* where the spectral radius of the Euler loop step I + dt J crosses 1 (bisection over "
      "[0.3, 1.0]); continuous-time boundary 1 / (alpha - a) = " +
      lookahead::FormatNumber(lookahead::PositionExampleCriticalHorizon(a, alpha));
  horizons_csv.WriteCsv(options.out / "stability_horizon.csv");

  // Figures.
  RenderWorkPrecision(measurements, problems, false, options.out / "work_precision_g");
  RenderWorkPrecision(measurements, problems, true, options.out / "work_precision_dgdu");
  RenderConvergence(measurements, problems, false, options.out / "convergence");
  RenderConvergence(measurements, problems, true, options.out / "tolerance_convergence");

  summary.Write(options.out / "summary.json");

  // Tables on stdout.
  std::printf("%s (seed %u, T = %g; relative max-norm errors)\n", kStudy, seed, kAccuracyHorizon);
  std::printf("%-11s %-14s %-12s %11s %11s %11s %8s %8s\n", "problem", "integrator", "setting",
              "error_g", "error_dgdu", "s/eval", "f evals", "sens");
  for (const Measurement& m : measurements) {
    std::printf("%-11s %-14s %-12s %11.3e %11.3e %11.3e %8lld %8lld\n", m.problem.c_str(),
                m.setting.config.name.c_str(), m.setting.label.c_str(), m.error_g, m.error_dgdu,
                m.seconds_per_eval, static_cast<long long>(m.statistics.rhs_evaluations),
                static_cast<long long>(m.statistics.sensitivity_rhs_evaluations));
  }
  std::printf("\nObserved orders (expected: euler 1, rk4 4)\n");
  for (const OrderFit& f : orders) {
    if (f.order) {
      std::printf("%-11s %-11s %-6s %7.3f (%zu points)\n", f.problem.c_str(), f.integrator.c_str(),
                  f.quantity.c_str(), *f.order, f.step_counts.size());
    } else {
      std::printf("%-11s %-11s %-6s %7s (%zu points)\n", f.problem.c_str(), f.integrator.c_str(),
                  f.quantity.c_str(), "n/a", f.step_counts.size());
    }
  }
  std::printf("\nAgreement of dg/du (max relative difference)\n");
  for (const AgreementRow& r : agreement) {
    std::printf("%-11s T=%-5g %-36s %-36s %10.2e\n", r.problem.c_str(), r.T, r.method_a.c_str(),
                r.method_b.c_str(), r.difference);
  }
  std::printf("\n");
  const lookahead::ClosedLoopCase& first = runs.front().spec;
  lookahead::PrintClosedLoopTable(
      "Closed loop pendulum_sine, T = " + lookahead::FormatNumber(first.T) +
          ", alpha = " + lookahead::FormatNumber(first.gain.final_alpha()) + ", loop " +
          lookahead::DescribeIntegrator(first.loop) +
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

  if (!references_ok) {
    for (const ReferenceCheck& c : checks) {
      if (c.passed()) continue;
      std::fprintf(stderr,
                   "%s: references disagree for %s at T = %g (%s): differences g %.3e, dg/du "
                   "%.3e, dg/dx %.3e > %.0e\n",
                   kStudy, c.problem.c_str(), c.T, c.compared.c_str(), c.difference_g,
                   c.difference_dgdu, c.difference_dgdx, c.limit);
    }
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  lookahead::StudyDescription description;
  description.name = kStudy;
  description.summary =
      "How accurate are g and dg/du? Error against closed forms (position example, random "
      "4-state LTI) and a cvodes-bdf 1e-12 reference (pendulum) for every lookahead integrator, "
      "work precision, observed orders, agreement of the derivative methods, and the closed-loop "
      "effect (pendulum_sine E, position-example T*). The shared flags change the closed-loop "
      "part only; --seed picks the random LTI plant. Writes summary.json, CSV tables and "
      "work-precision / convergence figures.";
  description.add_flags = [](CLI::App& app) {
    app.add_option("--reference-agreement", reference_agreement,
                   "required agreement of the cvodes-bdf and odeint-dopri5 pendulum references "
                   "(relative max-norm, > 0); the study fails (exit 1) beyond it")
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
