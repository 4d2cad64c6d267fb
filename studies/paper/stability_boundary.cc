// Stability boundary of the simulated loop (paper Sec. II.D,
// Proposition 2, and Sec. III.A: "T = 0.5 ... undamped oscillations ... obtained for T = 0.53").
//
// Question: how do the loop integrator and its step dt, and the lookahead integrator and its
// step count, move the stability boundary T* away from the continuous-time T* = 1 / (alpha - a)?
// Each row is one library call (FindCaseBoundaries, lookahead/analysis/case_boundary.h): T* is
// where the spectral radius of one loop step's Jacobian R(dt J) crosses 1 (continuous loop:
// where max Re lambda(J) crosses 0), found on a T grid and refined with TOMS 748, each crossing
// checked by simulating the loop just below and just above it (the envelope growth rate
// changes sign). Position example (a, alpha) in {(-1, 1), (0.5, 5)}; pendulum at the constant
// target pi/6 for alpha in {1, 8, 20}; the paper's 0.5 against 0.53 attributed to loop step and
// lookahead step. And the boundary while tracking (paper Fig. 5: pendulum following
// pi/6 + (pi/8) sin t): the crossings through 0 of the largest finite-time Lyapunov exponent
// over [5, 35] s (FindTrackingBoundaries, lookahead/analysis/tracking_boundary.h) in alpha at
// T = 0.15 and 0.2 and in T at alpha = 1, 8, 20, for the paper's Euler loop and for an RK4 loop
// of step 0.01 (the continuous loop's stand-in; --quick: its search at T = 0.15 only), each
// confirmed by perturbed runs, beside the
// boundary at rest of the mean target pi/6; and where Fig. 5's alpha = 1 run lies.
//
// Run:    stability_boundary [--out DIR] [--quick] [--loop-integrator NAME] [--dt DT]
//         [--lookahead-integrator NAME] [--lookahead-steps N] [--alpha A] [--rtol R --atol A]
//         (each given flag restricts the sweep to that value; --T and --preview do not apply:
//         T is searched, the target is constant)
// Writes: DIR/summary.json (boundaries, orders, explanation, map_timing, tracking, cases),
//         DIR/boundaries.csv, DIR/growth_rate_near_tstar.csv, DIR/stability_map.csv,
//         DIR/stability_map.{png,svg}, DIR/stability_map_dt.{png,svg},
//         DIR/tstar_vs_dt.{png,svg}, DIR/growth_rate_near_tstar.{png,svg}; a table on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/closed_loop_case.h"
#include "common/progress_reporter.h"
#include "common/study_options.h"
#include "lookahead/analysis/boundary_search.h"
#include "lookahead/analysis/case_boundary.h"
#include "lookahead/analysis/closed_loop_stability.h"
#include "lookahead/analysis/envelope_growth_rate.h"
#include "lookahead/analysis/line_fit.h"
#include "lookahead/analysis/parameter_grid.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/analysis/stability_map.h"
#include "lookahead/analysis/tracking_boundary.h"
#include "lookahead/analysis/tracking_lyapunov.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/interruption.h"
#include "lookahead/core/validation.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/case_boundary_report.h"
#include "lookahead/reporting/tracking_boundary_report.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

constexpr const char* kStudy = "stability_boundary";
// Root-finder tolerance on T (absolute): the golden values are guarded at a few times this.
constexpr double kRootTolerance = 1e-12;
// Relative offset from T* of the confirming simulations.
constexpr double kCheckOffset = 0.02;
// A simulation costs about (t_final / dt) x loop stages x lookahead steps x lookahead stages
// right-hand sides; rows above this budget are not simulated (reported as skipped).
constexpr double kSimulationBudget = 4e7;
// Differences of T* below this are rounding of the root (tolerance 1e-12): left out of the fits.
constexpr double kDifferenceFloor = 1e-10;

// One lookahead variant: an integrator with a step count, CVODES at a tolerance, or the exact
// LTI closed form.
struct LookaheadVariant {
  std::string name;  // "exact", "euler", "rk4", "cvodes-bdf"
  std::optional<int> steps;
  LookaheadSettings settings;
};

struct PlantCase {
  std::string plant_name;
  double a = 0.0;
  double alpha = 1.0;
  std::shared_ptr<const Plant> plant;
  Vector target;
  // The plant whose analytic lookahead gives T*_analytic (the plant itself for LTI, its
  // linearisation at the equilibrium for the pendulum).
  std::shared_ptr<const LtiPlant> linear_plant;
  double T_star_analytic = 0.0;
};

// One row of the study: the library's row with the study's plant case and lookahead variant.
struct StudyRow {
  PlantCase plant_case;
  LookaheadVariant lookahead;
  CaseBoundaryRow boundary;
};

// What the flags leave of the sweep.
struct Sweep {
  bool quick = false;
  std::vector<double> dts;
  std::vector<BoundaryLoop> loops;
  std::vector<LookaheadVariant> lookaheads;
  std::vector<std::pair<double, double>> position_cases;  // (a, alpha)
  std::vector<double> pendulum_alphas;
  BoundaryRange T_range;
  double check_t_final = 60.0;
};

LookaheadVariant MakeLookahead(const std::string& name, std::optional<int> steps,
                               const StudyOptions& options) {
  LookaheadVariant variant;
  variant.name = name;
  variant.steps = steps;
  if (name == "exact") {
    variant.settings.integrator.name = "rk4";
    variant.settings.derivative_method = "analytic";
    return variant;
  }
  variant.settings.integrator.name = name;
  variant.settings.derivative_method = options.Text("derivative_method").value_or("integrator");
  if (steps) variant.settings.integrator.step_count = *steps;
  if (!IsFixedStepIntegratorName(name)) {
    variant.settings.integrator.rtol = options.Number("rtol").value_or(1e-10);
    variant.settings.integrator.atol = options.Number("atol").value_or(1e-12);
  }
  return variant;
}

std::string LookaheadLabel(const LookaheadVariant& v) {
  if (v.name == "exact") return "exact";
  if (v.steps) return v.name + " " + std::to_string(*v.steps);
  std::ostringstream text;
  text << v.name << " rtol=" << v.settings.integrator.rtol;
  return text.str();
}

bool IsContinuous(const BoundaryLoop& loop) { return loop.integrator == "continuous"; }

std::string LoopLabel(const BoundaryLoop& loop) {
  if (IsContinuous(loop)) return "continuous";
  std::ostringstream text;
  text << loop.integrator << " dt=" << loop.dt;
  return text.str();
}

std::string RowLabel(const StudyRow& row) {
  std::ostringstream text;
  text << row.plant_case.plant_name << " a=" << row.plant_case.a
       << " alpha=" << row.plant_case.alpha << " loop " << LoopLabel(row.boundary.loop)
       << " lookahead " << LookaheadLabel(row.lookahead);
  return text.str();
}

std::vector<BoundaryLoop> SweepLoops(const StudyOptions& options, const std::vector<double>& dts) {
  std::vector<BoundaryLoop> loops;
  const std::vector<std::string> names =
      options.Has("loop_integrator") ? std::vector<std::string>{*options.Text("loop_integrator")}
                              : std::vector<std::string>{"continuous", "euler", "rk4"};
  for (const std::string& name : names) {
    // An adaptive loop integrator follows a tolerance: the continuous analysis applies.
    if (name == "continuous" || LoopSchemeForIntegrator(name) == LoopScheme::kContinuous) {
      loops.push_back({"continuous", 0.0});
    } else {
      for (double dt : dts) loops.push_back({name, dt});
    }
  }
  if (options.quick && !options.Has("loop_integrator")) {
    std::erase_if(loops,
                  [](const BoundaryLoop& l) { return l.integrator == "rk4" && l.dt != 0.01; });
  }
  return loops;
}

std::vector<LookaheadVariant> SweepLookaheads(const StudyOptions& options) {
  const bool quick = options.quick;
  std::vector<int> steps = quick ? std::vector<int>{100} : std::vector<int>{10, 100, 1000};
  if (options.Has("lookahead_steps")) steps = {static_cast<int>(*options.Number("lookahead_steps"))};
  const std::vector<std::string> names =
      options.Has("lookahead_integrator")
          ? std::vector<std::string>{*options.Text("lookahead_integrator")}
          : (quick ? std::vector<std::string>{"exact", "euler"}
                   : std::vector<std::string>{"exact", "euler", "rk4", "cvodes-bdf"});
  std::vector<LookaheadVariant> lookaheads;
  for (const std::string& name : names) {
    if (name == "exact" || !IsFixedStepIntegratorName(name)) {
      lookaheads.push_back(MakeLookahead(name, std::nullopt, options));
    } else {
      for (int s : steps) lookaheads.push_back(MakeLookahead(name, s, options));
    }
  }
  return lookaheads;
}

Sweep MakeSweep(const StudyOptions& options) {
  Sweep sweep;
  sweep.quick = options.quick;
  sweep.dts = options.quick ? std::vector<double>{0.01, 0.005}
                            : std::vector<double>{0.1, 0.05, 0.01, 0.005, 0.001};
  if (options.Has("dt")) sweep.dts = {*options.Number("dt")};
  sweep.loops = SweepLoops(options, sweep.dts);
  sweep.lookaheads = SweepLookaheads(options);
  sweep.position_cases = options.quick ? std::vector<std::pair<double, double>>{{-1.0, 1.0}}
                                       : std::vector<std::pair<double, double>>{{-1.0, 1.0},
                                                                               {0.5, 5.0}};
  if (options.Has("alpha")) {
    for (auto& c : sweep.position_cases) c.second = *options.Number("alpha");
  }
  sweep.pendulum_alphas = options.quick ? std::vector<double>{1.0}
                                        : std::vector<double>{1.0, 8.0, 20.0};
  if (options.Has("alpha")) sweep.pendulum_alphas = {*options.Number("alpha")};
  // T grid of the searches: log-spaced, dense enough that no two crossings share a cell.
  sweep.T_range = {0.02, 10.0, options.quick ? 120 : 240, true};
  sweep.check_t_final = options.quick ? 40.0 : 60.0;
  return sweep;
}

// The library call's settings for one plant case and lookahead: the sweep's T grid and root
// tolerance, and the confirming simulations at T*(1 -+ kCheckOffset).
CaseBoundarySpec BoundarySpec(const PlantCase& pc, const LookaheadVariant& lookahead,
                              std::vector<BoundaryLoop> loops, const Sweep& sweep) {
  CaseBoundarySpec spec;
  spec.label = pc.plant_name;
  spec.plant = lookahead.name == "exact" ? std::static_pointer_cast<const Plant>(pc.linear_plant)
                                         : pc.plant;
  spec.target = pc.target;
  spec.alpha = pc.alpha;
  spec.loops = std::move(loops);
  spec.lookahead = lookahead.settings;
  spec.T_range = sweep.T_range;
  spec.search.absolute_tolerance = kRootTolerance;
  spec.analytic = pc.T_star_analytic;
  spec.confirmation.enabled = true;
  spec.confirmation.relative_offset = kCheckOffset;
  spec.confirmation.t_final = sweep.check_t_final;
  spec.confirmation.fit_start = sweep.check_t_final / 3.0;
  spec.confirmation.perturbation = 1e-6;
  spec.confirmation.max_cost = kSimulationBudget;
  return spec;
}

// The last crossing of one loop with confirmation off (NaN when there is none).
double LastCrossing(CaseBoundarySpec spec, const BoundaryLoop& loop) {
  spec.loops = {loop};
  spec.confirmation.enabled = false;
  const std::vector<CaseBoundaryRow> rows = FindCaseBoundaries(spec);
  return rows.front().crossings.empty() ? std::nan("") : rows.front().crossings.back().location;
}

PlantCase PositionCase(double a, double alpha) {
  PlantCase pc;
  pc.plant_name = "position-with-drag";
  pc.a = a;
  pc.alpha = alpha;
  auto plant = std::make_shared<LtiPlant>(MakePositionWithDrag(a, 2.0));
  pc.plant = plant;
  pc.linear_plant = plant;
  pc.target = Vector::Zero(1);
  pc.T_star_analytic = PositionExampleCriticalHorizon(a, alpha);  // Proposition 2
  return pc;
}

std::vector<PlantCase> MakePlantCases(const Sweep& sweep, const StudyOptions& options) {
  std::vector<PlantCase> cases;
  for (const auto& [a, alpha] : sweep.position_cases) cases.push_back(PositionCase(a, alpha));
  auto pendulum = std::make_shared<InvertedPendulumPlant>(1.0, 0.2);
  const double r = std::numbers::pi / 6.0;
  // Linearisation at x* = (r, 0): x' = A (x - x*) + B (u - u*), written with an offset d so
  // that its equilibrium is the pendulum's: d = -A x* - B u*.
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, pendulum->a() * std::cos(r), -pendulum->b();
  B << 0, 1;
  C << 1, 0;
  Vector x_star(2);
  x_star << r, 0;
  const double u_star = -pendulum->a() * std::sin(r);
  const Vector d = -A * x_star - B * Vector::Constant(1, u_star);
  auto linear = std::make_shared<LtiPlant>(A, B, C, d, "pendulum-linearised");
  for (double alpha : sweep.pendulum_alphas) {
    PlantCase pc;
    pc.plant_name = "inverted-pendulum";
    pc.a = pendulum->a();
    pc.alpha = alpha;
    pc.plant = pendulum;
    pc.linear_plant = linear;
    pc.target = Vector::Constant(1, r);
    // T*_analytic: the continuous loop with the exact lookahead of the linearisation.
    pc.T_star_analytic = LastCrossing(BoundarySpec(pc, MakeLookahead("exact", {}, options), {},
                                                   sweep),
                                      {"continuous", 0.0});
    cases.push_back(pc);
  }
  return cases;
}

// --- Boundaries: one library call per (plant case, lookahead), a row per loop.
std::vector<StudyRow> ComputeBoundaries(const std::vector<PlantCase>& cases, const Sweep& sweep,
                                        const StudyOptions& options) {
  struct Job {
    PlantCase pc;
    LookaheadVariant lookahead;
    std::vector<BoundaryLoop> loops;
  };
  std::vector<Job> jobs;
  for (const PlantCase& pc : cases) {
    if (pc.plant_name == "position-with-drag") {
      for (const LookaheadVariant& la : sweep.lookaheads) {
        std::vector<BoundaryLoop> loops = sweep.loops;
        if (la.name == "cvodes-bdf") {
          // CVODES lookahead rows: the continuous loop and two steps suffice.
          std::erase_if(loops, [](const BoundaryLoop& l) {
            return !IsContinuous(l) && l.dt != 0.01 && l.dt != 0.001;
          });
        }
        jobs.push_back({pc, la, loops});
      }
    } else {
      // Pendulum: the paper's loop and the continuous limit, with the paper's lookahead and RK4.
      std::vector<BoundaryLoop> loops = {{"continuous", 0.0}, {"euler", 0.01}};
      if (!sweep.quick) loops.push_back({"rk4", 0.01});
      std::vector<LookaheadVariant> lookaheads = {MakeLookahead("exact", {}, options),
                                                  MakeLookahead("euler", 100, options)};
      if (!sweep.quick) lookaheads.push_back(MakeLookahead("rk4", 100, options));
      for (const LookaheadVariant& la : lookaheads) jobs.push_back({pc, la, loops});
    }
  }
  std::vector<StudyRow> rows;
  ProgressReporter progress(kStudy, "boundary searches with confirming simulations",
                            static_cast<long long>(jobs.size()));
  for (const Job& job : jobs) {
    if (!job.loops.empty()) {
      for (CaseBoundaryRow& row :
           FindCaseBoundaries(BoundarySpec(job.pc, job.lookahead, job.loops, sweep))) {
        rows.push_back({job.pc, job.lookahead, std::move(row)});
      }
    }
    progress.Advance();
  }
  progress.Finish();
  return rows;
}

// --- Orders of T*(dt) - T*_analytic (and - T*_continuous of the same lookahead) in dt.
struct OrderSeries {
  std::string label;
  std::vector<double> dt, difference;
  double a, alpha;
};

const StudyRow* FindRow(const std::vector<StudyRow>& rows, const PlantCase& pc,
                        const std::string& loop_name, double dt, const std::string& lookahead) {
  for (const StudyRow& row : rows) {
    if (row.plant_case.plant_name == pc.plant_name && row.plant_case.a == pc.a &&
        row.plant_case.alpha == pc.alpha && row.boundary.loop.integrator == loop_name &&
        (loop_name == "continuous" || row.boundary.loop.dt == dt) &&
        LookaheadLabel(row.lookahead) == lookahead)
      return &row;
  }
  return nullptr;
}

// The log-log slope of |y| against x over |y| > kDifferenceFloor (null with fewer than 2
// points) and the number of points it used.
std::pair<nlohmann::json, int> Order(const std::vector<double>& x, const std::vector<double>& y) {
  const std::optional<LineFit> fit = FitLogLogLine(x, y, kDifferenceFloor);
  if (fit) return {fit->slope, fit->points};
  const auto used = std::count_if(y.begin(), y.end(), [](double v) {
    return std::isfinite(v) && std::abs(v) > kDifferenceFloor;
  });
  return {nlohmann::json(), static_cast<int>(used)};
}

nlohmann::json ComputeOrders(const std::vector<StudyRow>& rows, const std::vector<PlantCase>& cases,
                             const Sweep& sweep, std::vector<OrderSeries>& series) {
  nlohmann::json orders = nlohmann::json::array();
  for (const PlantCase& pc : cases) {
    if (pc.plant_name != "position-with-drag") continue;
    for (const std::string loop_name : {"euler", "rk4"}) {
      for (const LookaheadVariant& la : sweep.lookaheads) {
        const std::string la_label = LookaheadLabel(la);
        std::vector<double> x, y, y_cont;
        const StudyRow* continuous = FindRow(rows, pc, "continuous", 0.0, la_label);
        for (double dt : sweep.dts) {
          const StudyRow* row = FindRow(rows, pc, loop_name, dt, la_label);
          if (!row || row->boundary.crossings.empty()) continue;
          const double T_star = row->boundary.crossings.back().location;
          x.push_back(dt);
          y.push_back(T_star - pc.T_star_analytic);
          y_cont.push_back(continuous && !continuous->boundary.crossings.empty()
                               ? T_star - continuous->boundary.crossings.back().location
                               : std::nan(""));
        }
        if (x.size() < 2) continue;
        const auto [slope, used] = Order(x, y);
        const auto [slope_cont, used_cont] = Order(x, y_cont);
        orders.push_back({{"plant", pc.plant_name},
                          {"a", pc.a},
                          {"alpha", pc.alpha},
                          {"loop_integrator", loop_name},
                          {"lookahead", la_label},
                          {"dt", x},
                          {"T_star_minus_analytic", y},
                          {"T_star_minus_continuous_loop", y_cont},
                          {"order_vs_analytic", slope},
                          {"points_vs_analytic", used},
                          {"order_vs_continuous_loop", slope_cont},
                          {"points_vs_continuous_loop", used_cont}});
        series.push_back({loop_name + " loop, " + la_label + " lookahead", x, y, pc.a, pc.alpha});
      }
    }
  }
  return orders;
}

// --- The paper's case (a = -1, alpha = 1, Euler loop dt = 0.01, Euler lookahead 100 steps).
struct PaperCase {
  PlantCase plant_case = PositionCase(-1.0, 1.0);
  BoundaryLoop loop{"euler", 0.01};
  LookaheadVariant euler100;
  LookaheadVariant exact;
};

std::unique_ptr<ClosedLoopStabilityAnalyzer> PaperAnalyzer(const PaperCase& paper) {
  const Plant& plant = *paper.plant_case.plant;
  return std::make_unique<ClosedLoopStabilityAnalyzer>(
      plant, FindEquilibrium(plant, paper.plant_case.target), paper.euler100.settings);
}

// Envelope growth rate of y - r of the paper's loop at horizon T over [fit_start, t_final]:
// from the equilibrium with x1 moved by 1e-6, or from rest (x0 = 0, u0 = 0) like the paper's run.
double PaperRunGrowthRate(const PaperCase& paper, const Sweep& sweep, double T, double t_final,
                          double fit_start, bool from_rest) {
  CaseBoundarySpec spec = BoundarySpec(paper.plant_case, paper.euler100, {paper.loop}, sweep);
  spec.confirmation.t_final = t_final;
  spec.confirmation.fit_start = fit_start;
  ClosedLoopCase run = BoundaryCheckCase(spec, paper.loop, T, spec.alpha);
  if (from_rest) {
    run.x0.setZero();
    run.u0.setZero();
  }
  return DeviationGrowthRate(RunClosedLoopCase(run).result, spec.target(0), fit_start);
}

nlohmann::json Explain(const PaperCase& paper, const Sweep& sweep, std::string& text) {
  const BoundaryLoop continuous{"continuous", 0.0};
  const CaseBoundarySpec exact = BoundarySpec(paper.plant_case, paper.exact, {}, sweep);
  const CaseBoundarySpec euler = BoundarySpec(paper.plant_case, paper.euler100, {}, sweep);
  const double t1 = LastCrossing(exact, continuous);
  const double t2 = LastCrossing(euler, continuous);
  const double t3 = LastCrossing(exact, paper.loop);
  const double t4 = LastCrossing(euler, paper.loop);
  const double loop_shift = t3 - t1, lookahead_shift = t2 - t1, total = t4 - t1;
  const double interaction = total - loop_shift - lookahead_shift;

  // What a 30 s run shows: the T where the envelope growth rate of the paper's run (x0 = 0,
  // u0 = 0, ramp r = 2) over [5, 30] s is zero, and the growth near T*.
  auto run_rate = [&](double T) { return PaperRunGrowthRate(paper, sweep, T, 30.0, 5.0, true); };
  BoundarySearchOptions loose;
  loose.absolute_tolerance = 1e-6;  // each evaluation is a 30 s simulation
  const auto run_crossings =
      FindCrossings(run_rate, LinearGrid(0.45, 0.6, sweep.quick ? 4 : 7), loose);
  const double T_run_zero = run_crossings.empty() ? std::nan("") : run_crossings.back().location;
  const double rate_05 = run_rate(0.5), rate_053 = run_rate(0.53);
  auto analyzer = PaperAnalyzer(paper);
  const double predicted_05 = analyzer->GrowthRate({LoopScheme::kEuler, 0.01}, 0.5, 1.0);
  const double predicted_053 = analyzer->GrowthRate({LoopScheme::kEuler, 0.01}, 0.53, 1.0);

  nlohmann::json explanation = {
      {"loop_step", 0.01},
      {"lookahead_steps", 100},
      {"T_star_continuous_loop_exact_lookahead", t1},
      {"T_star_continuous_loop_euler_lookahead", t2},
      {"T_star_euler_loop_exact_lookahead", t3},
      {"T_star_paper_loop_euler_lookahead", t4},
      {"shift_from_loop_step", loop_shift},
      {"shift_from_lookahead_step", lookahead_shift},
      {"shift_total", total},
      {"shift_interaction", interaction},
      {"T_where_30s_run_envelope_rate_is_zero", T_run_zero},
      {"run_growth_rate_at_T_050", rate_05},
      {"run_growth_rate_at_T_053", rate_053},
      {"predicted_growth_rate_at_T_050", predicted_05},
      {"predicted_growth_rate_at_T_053", predicted_053},
      {"amplitude_factor_over_30s_at_T_050", std::exp(30.0 * predicted_05)},
      {"amplitude_factor_over_30s_at_T_053", std::exp(30.0 * predicted_053)},
  };
  char buffer[4096];
  std::snprintf(
      buffer, sizeof buffer,
      "Position example a = -1, alpha = 1: the continuous loop with the exact lookahead has "
      "T* = %.6f (Proposition 2: 0.5). The paper's discretisation (Euler loop dt = 0.01, Euler "
      "lookahead 100 steps) moves it to T* = %.6f (%+.4f). The Euler loop step alone moves it "
      "by %+.4f (T* = %.6f, %.1f%% of the shift); the Euler lookahead alone by %+.1e "
      "(T* = %.6f): for this plant every Runge-Kutta lookahead gives dg/dx2 - a dg/du = T "
      "exactly, so the continuous boundary ignores the lookahead step; with the Euler loop the "
      "lookahead adds %+.1e. The loop step, not the lookahead, moves the boundary, by about "
      "%.2f dt. The boundary is not at 0.53: at T = 0.53 the paper's loop decays at %.4f 1/s "
      "(amplitude x %.3f over 30 s) and at T = 0.5 it grows at %.4f 1/s (x %.3f over 30 s), "
      "both slow enough that a 30 s plot looks nearly undamped; the envelope rate of the "
      "paper's 30 s run from rest is zero at T = %.4f.",
      t1, t4, total, loop_shift, t3, 100.0 * loop_shift / total, lookahead_shift, t2,
      t4 - t3, loop_shift / 0.01, predicted_053, std::exp(30.0 * predicted_053), predicted_05,
      std::exp(30.0 * predicted_05), T_run_zero);
  text = buffer;
  explanation["text"] = text;
  return explanation;
}

// --- Growth rate against T near T* (paper loop): predicted ln(rho)/dt and simulated.
void GrowthRateNearTStar(const PaperCase& paper, const Sweep& sweep, double T_paper_discrete,
                         const StudyOptions& options) {
  CsvTable growth_csv({"T", "predicted_growth_rate", "simulated_growth_rate_perturbed",
                       "simulated_growth_rate_30s_from_rest"});
  const LoopDiscretization paper_loop{LoopScheme::kEuler, 0.01};
  auto analyzer = PaperAnalyzer(paper);
  std::vector<double> growth_T, growth_predicted;
  for (double T : LinearGrid(0.42, 0.62, 81)) {
    growth_T.push_back(T);
    growth_predicted.push_back(analyzer->GrowthRate(paper_loop, T, 1.0));
  }
  const std::vector<double> sampled = LinearGrid(0.44, 0.60, sweep.quick ? 5 : 17);
  std::vector<double> sim(sampled.size()), run(sampled.size());
  std::vector<std::future<void>> futures;
  for (std::size_t i = 0; i < sampled.size(); ++i) {
    futures.push_back(std::async(std::launch::async, [&, i]() {
      sim[i] = PaperRunGrowthRate(paper, sweep, sampled[i], 60.0, 20.0, false);
      run[i] = PaperRunGrowthRate(paper, sweep, sampled[i], 30.0, 5.0, true);
    }));
    if (futures.size() >= 2) {
      for (auto& f : futures) f.get();
      futures.clear();
    }
  }
  for (auto& f : futures) f.get();
  for (std::size_t i = 0; i < sampled.size(); ++i) {
    growth_csv.AddRow({sampled[i], analyzer->GrowthRate(paper_loop, sampled[i], 1.0), sim[i],
                       run[i]});
  }
  Figure figure;
  figure.title = "Envelope growth rate near T*\nposition example a = -1, alpha = 1; paper's "
                 "loop: Euler dt = 0.01, Euler lookahead 100 steps";
  figure.x_label = "lookahead horizon T (s)";
  figure.y_label = "growth rate of |x1 - x1*| envelope (1/s)";
  figure.series.push_back({"predicted ln(rho)/dt", growth_T, growth_predicted, "lines", "", 2.0});
  figure.series.push_back({"simulated, 60 s from a 1e-6 perturbation", sampled, sim, "points",
                           "", 2.0});
  figure.series.push_back({"simulated, the paper's 30 s run from rest (fit over 5-30 s)",
                           sampled, run, "points", "", 2.0});
  figure.series.push_back({"zero", {0.42, 0.62}, {0.0, 0.0}, "dotted", "#000000", 1.0});
  const double ymin = *std::min_element(growth_predicted.begin(), growth_predicted.end());
  const double ymax = *std::max_element(growth_predicted.begin(), growth_predicted.end());
  figure.series.push_back({"T* = 0.5 (continuous, Proposition 2)", {0.5, 0.5}, {ymin, ymax},
                           "dashed", "#555555", 1.5});
  figure.series.push_back({"discrete T* (spectral radius = 1)", {T_paper_discrete, T_paper_discrete},
                           {ymin, ymax}, "dashdot", "#d62728", 1.5});
  figure.series.push_back({"T = 0.53 (paper: looks undamped)", {0.53, 0.53}, {ymin, ymax},
                           "dotted", "#2ca02c", 1.5});
  figure.legend = LegendPosition::kBelow;
  RenderOptions render;
  render.height = 800;
  RenderFigure(figure, options.out / "growth_rate_near_tstar", render);
  growth_csv.WriteCsv(options.out / "growth_rate_near_tstar.csv");
}

// --- Stability map of the paper's loop over (T, alpha), with the analytic and discrete T*.
nlohmann::json TAlphaMap(const PaperCase& paper, const Sweep& sweep, const StudyOptions& options) {
  nlohmann::json map_timing;
  const int size = sweep.quick ? 40 : 400;
  const std::vector<double> T_axis = LinearGrid(0.02, 1.5, size);
  const std::vector<double> alpha_axis = LinearGrid(0.2, 10.0, size);
  const LoopDiscretization paper_loop{LoopScheme::kEuler, 0.01};
  const std::unique_ptr<ClosedLoopStabilityAnalyzer> prototype = PaperAnalyzer(paper);
  ProgressReporter progress(kStudy, "map rows (T x alpha)", size);
  StabilityMapOptions map_options;
  map_options.progress = [&](long long done, long long) { progress.Update(done); };
  StabilityMapStatistics statistics;
  const Matrix rho = EvaluateOnGrid(
      T_axis, alpha_axis,
      [&]() -> GridFunction {
        std::shared_ptr<ClosedLoopStabilityAnalyzer> analyzer = prototype->Clone();
        return [analyzer, paper_loop](double T, double alpha) {
          return analyzer->SpectralRadius(paper_loop, T, alpha);
        };
      },
      map_options, &statistics);
  progress.Finish();
  map_timing = {{"grid", {size, size}},
                {"points", statistics.points},
                {"seconds", statistics.wall_seconds},
                {"threads", statistics.threads},
                {"points_per_second", statistics.points / statistics.wall_seconds},
                {"what", "spectral radius of R(dt J) over (T, alpha), Euler loop dt = 0.01, "
                         "Euler lookahead 100 steps, position example a = -1"}};

  // Discrete T* curve: per alpha the crossings of rho - 1 along T, refined.
  std::vector<double> curve_T, curve_alpha;
  auto refine = prototype->Clone();
  const std::size_t stride = sweep.quick ? 1 : 4;
  for (std::size_t j = 0; j < alpha_axis.size(); j += stride) {
    std::vector<double> column(T_axis.size());
    for (std::size_t i = 0; i < T_axis.size(); ++i) column[i] = std::expm1(std::log(rho(i, j)));
    BoundarySearchOptions search;
    search.absolute_tolerance = 1e-9;
    const double alpha = alpha_axis[j];
    for (const Crossing& c : FindCrossingsFromSamples(
             [&](double T) { return refine->Indicator(paper_loop, T, alpha); }, T_axis, column,
             search)) {
      curve_T.push_back(c.location);
      curve_alpha.push_back(alpha);
    }
  }
  std::vector<double> analytic_T, analytic_alpha;
  for (double alpha : alpha_axis) {
    const double T = 1.0 / (alpha + 1.0);
    if (T >= T_axis.front() && T <= T_axis.back()) {
      analytic_T.push_back(T);
      analytic_alpha.push_back(alpha);
    }
  }
  HeatMap map;
  map.title = "Spectral radius rho of one loop step, position example a = -1\nEuler loop "
              "dt = 0.01, Euler lookahead 100 steps; colours clipped to [0.99, 1.01]";
  map.x_label = "lookahead horizon T (s)";
  map.y_label = "speed-up alpha";
  map.colorbar_label = "spectral radius rho";
  map.x = T_axis;
  map.y = alpha_axis;
  map.z = rho.cwiseMax(0.99).cwiseMin(1.01);
  map.z_range = AxisRange{0.99, 1.01};
  map.overlays.push_back({"continuous T* = 1/(alpha - a) (Proposition 2)", analytic_T,
                          analytic_alpha, "lines", "#ffffff", 2.5});
  map.overlays.push_back({"discrete T* (rho = 1, TOMS 748)", curve_T, curve_alpha, "points",
                          "#000000", 1.0});
  RenderFigure(map, options.out / "stability_map");

  CsvTable map_csv({"T", "alpha", "spectral_radius"});
  for (std::size_t i = 0; i < T_axis.size(); ++i) {
    for (std::size_t j = 0; j < alpha_axis.size(); ++j) {
      map_csv.AddRow({T_axis[i], alpha_axis[j], rho(i, j)});
    }
  }
  map_csv.WriteCsv(options.out / "stability_map.csv");

  return map_timing;
}

// --- (T, dt) at alpha = 1: the growth rate per unit time ln(rho)/dt (dt on a log10 axis).
void TDtMap(const PaperCase& paper, const Sweep& sweep, const StudyOptions& options) {
  const std::unique_ptr<ClosedLoopStabilityAnalyzer> prototype = PaperAnalyzer(paper);
  const std::vector<double> log_dt = LinearGrid(-3.0, -1.0, sweep.quick ? 20 : 100);
  const std::vector<double> T_axis_dt = LinearGrid(0.3, 0.8, sweep.quick ? 40 : 200);
  const Matrix rate = EvaluateOnGrid(T_axis_dt, log_dt, [&]() -> GridFunction {
    std::shared_ptr<ClosedLoopStabilityAnalyzer> analyzer = prototype->Clone();
    return [analyzer](double T, double l) {
      return analyzer->GrowthRate({LoopScheme::kEuler, std::pow(10.0, l)}, T, 1.0);
    };
  });
  std::vector<double> dt_curve_T, dt_curve_l;
  auto refine_dt = prototype->Clone();
  for (std::size_t j = 0; j < log_dt.size(); ++j) {
    std::vector<double> column(T_axis_dt.size());
    for (std::size_t i = 0; i < T_axis_dt.size(); ++i) column[i] = rate(i, j);
    const LoopDiscretization loop{LoopScheme::kEuler, std::pow(10.0, log_dt[j])};
    for (const Crossing& c : FindCrossingsFromSamples(
             [&](double T) { return refine_dt->Indicator(loop, T, 1.0); }, T_axis_dt, column)) {
      dt_curve_T.push_back(c.location);
      dt_curve_l.push_back(log_dt[j]);
    }
  }
  HeatMap dt_map;
  dt_map.title = "Growth rate ln(rho)/dt of the Euler loop over (T, dt)\nEuler lookahead 100 "
                 "steps, a = -1, alpha = 1; colours clipped to [-0.5, 0.5] 1/s";
  dt_map.x_label = "lookahead horizon T (s)";
  dt_map.y_label = "log10 of the loop step dt (s)";
  dt_map.colorbar_label = "growth rate (1/s)";
  dt_map.x = T_axis_dt;
  dt_map.y = log_dt;
  dt_map.z = rate.cwiseMax(-0.5).cwiseMin(0.5);
  dt_map.z_range = AxisRange{-0.5, 0.5};
  dt_map.overlays.push_back({"continuous T* = 0.5", {0.5, 0.5}, {-3.0, -1.0}, "lines",
                             "#ffffff", 2.5});
  dt_map.overlays.push_back({"discrete T*(dt)", dt_curve_T, dt_curve_l, "lines", "#000000",
                             2.0});
  RenderFigure(dt_map, options.out / "stability_map_dt");
}

// --- |T*(dt) - T*_analytic| against dt (log-log), one panel per position case.
void TStarFigure(const std::vector<PlantCase>& cases, const std::vector<OrderSeries>& order_series,
                 const StudyOptions& options) {
  MultiPanelFigure figure;
  figure.title = "|T*(dt) - T*_analytic| against the loop step (position example); the lookahead "
                 "variants coincide: the loop step sets the shift (Euler ~ dt, RK4 ~ dt^5)";
  for (const PlantCase& pc : cases) {
    if (pc.plant_name != "position-with-drag") continue;
    Figure panel;
    std::ostringstream title;
    title << "a = " << pc.a << ", alpha = " << pc.alpha
          << ", T*_analytic = " << 1.0 / (pc.alpha - pc.a);
    panel.title = title.str();
    panel.x_label = "loop step dt (s)";
    panel.y_label = "|T* - T*_analytic| (s)";
    panel.log_x = true;
    panel.log_y = true;
    for (const OrderSeries& s : order_series) {
      if (s.a != pc.a || s.alpha != pc.alpha) continue;
      // Lines of one lookahead family per panel would be too many: show exact, euler 100 and
      // rk4 100 (and 1000), which separate loop and lookahead errors.
      if (s.label.find("lookahead") == std::string::npos) continue;
      const bool keep = s.label.find("exact") != std::string::npos ||
                        s.label.find(" 100 ") != std::string::npos ||
                        s.label.find("euler 1000") != std::string::npos;
      if (!keep) continue;
      Series series;
      series.label = s.label;
      series.style = "linespoints";
      for (std::size_t i = 0; i < s.dt.size(); ++i) {
        if (std::abs(s.difference[i]) > kDifferenceFloor) {
          series.x.push_back(s.dt[i]);
          series.y.push_back(std::abs(s.difference[i]));
        }
      }
      if (!series.x.empty()) panel.series.push_back(series);
    }
    panel.legend = LegendPosition::kBelow;
    if (!panel.series.empty()) figure.panels.push_back(panel);
  }
  if (!figure.panels.empty()) {
    RenderOptions render;
    render.width = 1400;
    render.height = 800;
    RenderFigure(figure, options.out / "tstar_vs_dt", render);
  }
}

// The study's boundaries row: the library's JSON with the plant parameter a.
nlohmann::json RowJson(const StudyRow& row) {
  nlohmann::json j = CaseBoundaryRowToJson(row.boundary);
  j["a"] = row.plant_case.a;
  return j;
}

nlohmann::json CaseJson(const StudyRow& row, const nlohmann::json& j) {
  nlohmann::json case_json;
  case_json["label"] = RowLabel(row);
  case_json["params"] = {{"plant", j["plant"]},
                         {"a", j["a"]},
                         {"alpha", j["alpha"]},
                         {"loop_integrator", j["loop_integrator"]},
                         {"dt", j["dt"]},
                         {"lookahead_integrator", j["lookahead_integrator"]},
                         {"lookahead_steps", j["lookahead_steps"]},
                         {"derivative_method", j["derivative_method"]}};
  case_json["metrics"] = {{"T_star", j["T_star"]},
                          {"T_star_analytic", j["T_star_analytic"]},
                          {"T_star_minus_analytic", j["T_star_minus_analytic"]},
                          {"simulation_checks", j["simulation_checks"]}};
  return case_json;
}

void AddCsvRows(const StudyRow& row, CsvTable& csv) {
  const CaseBoundaryRow& b = row.boundary;
  for (std::size_t c = 0; c < b.crossings.size(); ++c) {
    const CrossingCheck& check = b.checks[c];
    csv.AddMixedRow({row.plant_case.plant_name, row.plant_case.a, row.plant_case.alpha,
                     b.loop.integrator, IsContinuous(b.loop) ? std::nan("") : b.loop.dt,
                     row.lookahead.name,
                     row.lookahead.steps ? static_cast<double>(*row.lookahead.steps)
                                         : std::nan(""),
                     static_cast<double>(c), b.crossings[c].location,
                     static_cast<double>(b.crossings[c].direction), row.plant_case.T_star_analytic,
                     check.simulated ? check.growth_rate_below : std::nan(""),
                     check.simulated ? check.growth_rate_above : std::nan(""),
                     check.simulated ? std::string(check.confirmed ? "yes" : "NO")
                                     : std::string("skipped")});
  }
}

struct CheckCount {
  int checked = 0;
  int confirmed = 0;
};

CheckCount CountChecks(const std::vector<StudyRow>& rows) {
  CheckCount count;
  for (const StudyRow& row : rows) {
    for (const CrossingCheck& check : row.boundary.checks) {
      count.checked += check.simulated ? 1 : 0;
      count.confirmed += check.simulated && check.confirmed ? 1 : 0;
    }
  }
  return count;
}

// --- summary.json and boundaries.csv.
void WriteOutputs(const std::vector<StudyRow>& rows, const Sweep& sweep, nlohmann::json sections,
                  const StudyOptions& options,
                  std::chrono::steady_clock::time_point study_start) {
  CsvTable csv({"plant", "a", "alpha", "loop_integrator", "dt", "lookahead_integrator",
                "lookahead_steps", "crossing", "T_star", "direction", "T_star_analytic",
                "sim_rate_below", "sim_rate_above", "confirmed"});
  JsonSummary summary(kStudy, options.command_line);
  nlohmann::json boundaries = nlohmann::json::array();
  for (const StudyRow& row : rows) {
    const nlohmann::json j = RowJson(row);
    boundaries.push_back(j);
    summary.AddCase(CaseJson(row, j));
    AddCsvRows(row, csv);
  }
  csv.WriteCsv(options.out / "boundaries.csv");
  const CheckCount count = CountChecks(rows);
  summary.root()["options"] = options.ToJson();
  summary.root()["boundaries"] = boundaries;
  for (auto& [key, value] : sections.items()) summary.root()[key] = value;
  summary.root()["root_tolerance"] = kRootTolerance;
  summary.root()["simulation_checks"] = {{"checked", count.checked},
                                         {"confirmed", count.confirmed}};
  summary.root()["T_grid"] = {{"min", sweep.T_range.min},
                              {"max", sweep.T_range.max},
                              {"points", sweep.T_range.points},
                              {"spacing", "logarithmic"}};
  summary.root()["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - study_start).count();
  summary.Write(options.out / "summary.json");
}

// --- The table on stdout.
void PrintTables(const std::vector<StudyRow>& rows, const nlohmann::json& orders,
                 const nlohmann::json& map_timing, const std::string& explanation_text) {
  std::printf("%-20s %5s %5s %-16s %-16s %-28s %12s %9s\n", "plant", "a", "alpha", "loop",
              "lookahead", "T* (all crossings)", "T*_analytic", "sim");
  for (const StudyRow& row : rows) {
    std::ostringstream crossings;
    for (std::size_t c = 0; c < row.boundary.crossings.size(); ++c) {
      if (c) crossings << ", ";
      char b[32];
      std::snprintf(b, sizeof b, "%.6f", row.boundary.crossings[c].location);
      crossings << b;
    }
    std::string sim = "-";
    for (const CrossingCheck& check : row.boundary.checks) {
      if (check.simulated) sim = check.confirmed ? "ok" : "FAILED";
    }
    std::printf("%-20s %5g %5g %-16s %-16s %-28s %12.6f %9s\n",
                row.plant_case.plant_name.c_str(), row.plant_case.a, row.plant_case.alpha,
                LoopLabel(row.boundary.loop).c_str(), LookaheadLabel(row.lookahead).c_str(),
                crossings.str().c_str(), row.plant_case.T_star_analytic, sim.c_str());
  }
  std::printf("\nObserved order of T*(dt) - T*_analytic in dt (log-log slope; differences below "
              "%g left out):\n", kDifferenceFloor);
  for (const auto& o : orders) {
    auto show = [](const nlohmann::json& v) {
      return v.is_null() ? std::string("n/a") : std::to_string(v.get<double>());
    };
    std::printf("  a=%g alpha=%g %-6s loop, %-18s lookahead: vs analytic %s (%d pts), vs "
                "continuous loop %s (%d pts)\n",
                o["a"].get<double>(), o["alpha"].get<double>(),
                o["loop_integrator"].get<std::string>().c_str(),
                o["lookahead"].get<std::string>().c_str(), show(o["order_vs_analytic"]).c_str(),
                o["points_vs_analytic"].get<int>(), show(o["order_vs_continuous_loop"]).c_str(),
                o["points_vs_continuous_loop"].get<int>());
  }
  const CheckCount count = CountChecks(rows);
  std::printf("\nSimulation checks: %d of %d crossings confirmed (envelope growth changes sign "
              "at T*(1 -+ %g)).\n", count.confirmed, count.checked, kCheckOffset);
  std::printf("Map %dx%d: %.3f s on %d threads (%.0f points/s).\n",
              map_timing["grid"][0].get<int>(), map_timing["grid"][1].get<int>(),
              map_timing["seconds"].get<double>(), map_timing["threads"].get<int>(),
              map_timing["points_per_second"].get<double>());
  std::printf("\n%s\n", explanation_text.c_str());
}

// --- The tracking boundary of paper Fig. 5 (tracking_boundary.h).

// The continuous loop's stand-in (the linearisation needs a step map): RK4 at the paper's step,
// whose boundary at rest differs from the continuous one by O(dt^5) (studies/FINDINGS.md).
constexpr double kTrackingFineStep = 0.01;

// Fig. 5's case at alpha = 1: the pendulum (a = 1, b = 0.2) following pi/6 + (pi/8) sin t with
// preview t+T (Eq. 15), T = 0.15, the paper's Euler lookahead (100 steps), to t = 35 s, with
// loop `loop` of step dt.
ClosedLoopCase Fig5Case(const std::string& loop, double dt) {
  ClosedLoopCase c;
  c.label = "pendulum sine";
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(
      Vector::Constant(1, std::numbers::pi / 6), Vector::Constant(1, std::numbers::pi / 8), 1.0);
  c.predictor.horizon = 0.15;
  c.simulation.loop.name = loop;
  c.simulation.loop.step_size = dt;
  c.simulation.t_final = 35.0;
  c.error_window = {5.0, 35.0};
  return c;
}

// One search: alpha at T (T > 0) or T at alpha (alpha > 0), on `points` grid points.
nlohmann::json TrackingSearch(const ClosedLoopCase& base, double T, double alpha, int points,
                              double tolerance) {
  TrackingBoundarySpec spec;
  spec.base = base;
  spec.window = {5.0, 35.0};
  spec.T = T > 0.0 ? T : base.predictor.horizon;
  spec.alpha = alpha > 0.0 ? alpha : 1.0;
  spec.T_range = {0.05, 3.0, points, true};
  spec.alpha_range = {1.0, 20.0, points, true};
  spec.search = {0.0, tolerance, 40, false};  // relative: each evaluation is a 35 s run
  spec.threads = 1;  // the searches run side by side (TrackingSection)
  const BoundaryParameter parameter =
      T > 0.0 ? BoundaryParameter::kAlpha : BoundaryParameter::kHorizon;
  nlohmann::json j = TrackingBoundaryRowToJson(FindTrackingBoundary(spec, parameter));
  j["loop"] = base.simulation.loop.name + " dt=" + FormatNumber(*base.simulation.loop.step_size);
  return j;
}

// The boundary at rest of the mean target pi/6 for the same loop: alpha* at T and T* at alpha.
double RestCrossing(const ClosedLoopCase& base, const LookaheadVariant& lookahead, double T,
                    double alpha) {
  CaseBoundarySpec spec;
  spec.plant = base.plant;
  spec.target = Vector::Constant(1, std::numbers::pi / 6);
  spec.lookahead = lookahead.settings;
  spec.loops = {{base.simulation.loop.name, *base.simulation.loop.step_size}};
  spec.T = T > 0.0 ? T : 1.0;
  spec.alpha = alpha > 0.0 ? alpha : 1.0;
  spec.T_range = {0.05, 3.0, 120, true};
  spec.alpha_range = {1.0, 20.0, 120, true};
  const CaseBoundaryRow row =
      (T > 0.0 ? FindCaseBoundariesInAlpha(spec) : FindCaseBoundaries(spec)).front();
  return row.crossings.empty() ? std::nan("") : row.crossings.back().location;
}

nlohmann::json TrackingSection(const LookaheadVariant& euler100, bool quick, std::string& text) {
  const auto start = std::chrono::steady_clock::now();
  const int points = quick ? 4 : 6;
  // The crossings' relative bracket: well inside the confirmations' 2 % sides.
  const double tolerance = quick ? 5e-3 : 1e-3;
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json rest = nlohmann::json::array();
  // Each evaluation is a 35 s run with its linearisation, the RK4 loop's four times the Euler
  // loop's: --quick keeps the RK4 loop's search in alpha at T = 0.15 only.
  const bool all_fine = !quick;
  struct Search {
    ClosedLoopCase base;
    double T, alpha;  // T > 0: in alpha at T; else in T at alpha
  };
  std::vector<Search> searches;
  for (const auto& [loop, dt] : {std::pair{std::string("euler"), 0.01},
                                 std::pair{std::string("rk4"), kTrackingFineStep}}) {
    const bool fine = loop == "rk4";
    for (const double T : {0.15, 0.2}) {
      if (!fine || all_fine || T == 0.15) searches.push_back({Fig5Case(loop, dt), T, 0.0});
    }
    for (const double alpha : {1.0, 8.0, 20.0}) {
      if (!fine || all_fine) searches.push_back({Fig5Case(loop, dt), 0.0, alpha});
    }
  }
  // The searches side by side (each on one thread: its refinement is sequential), in order.
  const auto interruption = CurrentInterruption();
  std::vector<std::future<nlohmann::json>> futures;
  for (const Search& search : searches) {
    futures.push_back(std::async(std::launch::async, [&search, &interruption, points, tolerance] {
      const ForwardedInterruption forwarded(interruption);
      return TrackingSearch(search.base, search.T, search.alpha, points, tolerance);
    }));
  }
  ProgressReporter progress(kStudy, "tracking boundary searches (Fig. 5)",
                            static_cast<long long>(searches.size()));
  for (std::size_t i = 0; i < searches.size(); ++i) {
    rows.push_back(futures[i].get());
    const Search& search = searches[i];
    if (search.T > 0.0) {
      rest.push_back({{"loop", rows.back()["loop"]}, {"T", search.T},
                      {"alpha_star", NumberOrNull(RestCrossing(search.base, euler100, search.T,
                                                                0.0))}});
    } else {
      rest.push_back({{"loop", rows.back()["loop"]}, {"alpha", search.alpha},
                      {"T_star", NumberOrNull(RestCrossing(search.base, euler100, 0.0,
                                                           search.alpha))}});
    }
    progress.Update(static_cast<long long>(i + 1));
  }
  progress.Finish();
  // Fig. 5's alpha = 1 run (Euler loop, T = 0.15): its exponent while the state is of order 1.
  const ClosedLoopCase fig5 = Fig5Case("euler", 0.01);
  const TrackingLyapunovExponents early = ComputeTrackingLyapunovExponents(fig5, {0.0, 5.0});
  auto analyzer = std::make_unique<ClosedLoopStabilityAnalyzer>(
      *fig5.plant, FindEquilibrium(*fig5.plant, Vector::Constant(1, std::numbers::pi / 6)),
      euler100.settings);
  const double rest_rate = analyzer->GrowthRate({LoopScheme::kEuler, 0.01}, 0.15, 1.0);
  const nlohmann::json& at_015 = rows[0];  // Euler loop, in alpha at T = 0.15
  const nlohmann::json& at_alpha1 = rows[2];  // Euler loop, in T at alpha = 1
  auto last = [](const nlohmann::json& row, const std::string& key) {
    return row[key].empty() ? std::nan("") : row[key].back().get<double>();
  };
  nlohmann::json fig5_json = {
      {"alpha_star_tracking_T015", NumberOrNull(last(at_015, "alpha_star"))},
      {"alpha_star_rest_T015", rest[0]["alpha_star"]},
      {"T_star_tracking_alpha1", NumberOrNull(last(at_alpha1, "T_star"))},
      {"T_star_rest_alpha1", rest[2]["T_star"]},
      {"largest_exponent_alpha1_T015_window_5_35", at_015["largest_exponent"][0]},
      {"largest_exponent_alpha1_T015_window_0_5",
       NumberOrNull(early.exponents.size() ? early.exponents[0] : std::nan(""))},
      {"rest_growth_rate_alpha1_T015", NumberOrNull(rest_rate)},
  };
  char buffer[2048];
  std::snprintf(
      buffer, sizeof buffer,
      "Fig. 5 (pendulum, r = pi/6 + (pi/8) sin t, paper's Euler loop and lookahead): at "
      "T = 0.15 tracking holds for alpha above alpha* = %.4g (largest Lyapunov exponent over "
      "[5, 35] s through 0; at rest at the mean target pi/6: alpha* = %.4g). At alpha = 1 the "
      "tracking boundary is T* = %.4g (at rest %.4g): Fig. 5's T = 0.15 lies below both, so "
      "the loop is unstable even at the mean target (growth rate at rest %.3g 1/s) and the "
      "exponent is %+.3g 1/s over [0, 5] s while the state is still of order 1: nearby runs "
      "separate from the start and the run grows without bound.",
      last(at_015, "alpha_star"), rest[0]["alpha_star"].is_null() ? std::nan("")
                                                                 : rest[0]["alpha_star"].get<double>(),
      last(at_alpha1, "T_star"),
      rest[2]["T_star"].is_null() ? std::nan("") : rest[2]["T_star"].get<double>(), rest_rate,
      early.exponents.size() ? early.exponents[0] : std::nan(""));
  text = buffer;
  fig5_json["text"] = text;
  return {{"window", {5.0, 35.0}},
          {"grid_points", points},
          {"relative_tolerance", tolerance},
          {"rows", rows},
          {"rest_mean_target", rest},
          {"fig5", fig5_json},
          {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                          .count()}};
}

int Run(const StudyOptions& options) {
  const auto study_start = std::chrono::steady_clock::now();
  const Sweep sweep = MakeSweep(options);
  const std::vector<PlantCase> cases = MakePlantCases(sweep, options);
  const std::vector<StudyRow> rows = ComputeBoundaries(cases, sweep, options);
  std::vector<OrderSeries> order_series;
  const nlohmann::json orders = ComputeOrders(rows, cases, sweep, order_series);

  PaperCase paper;
  paper.euler100 = MakeLookahead("euler", 100, options);
  paper.exact = MakeLookahead("exact", {}, options);
  std::string explanation_text;
  const nlohmann::json explanation = Explain(paper, sweep, explanation_text);
  GrowthRateNearTStar(paper, sweep,
                      explanation["T_star_paper_loop_euler_lookahead"].get<double>(), options);
  const nlohmann::json map_timing = TAlphaMap(paper, sweep, options);
  TDtMap(paper, sweep, options);
  TStarFigure(cases, order_series, options);
  std::string tracking_text;
  const nlohmann::json tracking = TrackingSection(paper.euler100, options.quick, tracking_text);

  WriteOutputs(rows, sweep,
               {{"orders", orders},
                {"explanation", explanation},
                {"map_timing", map_timing},
                {"tracking", tracking}},
               options, study_start);
  PrintTables(rows, orders, map_timing, explanation_text);
  std::printf("\n%s (%.1f s)\n", tracking_text.c_str(), tracking["seconds"].get<double>());
  return 0;
}

}  // namespace
}  // namespace lookahead

int main(int argc, char** argv) {
  lookahead::StudyDescription description;
  description.name = lookahead::kStudy;
  description.summary =
      "Where the discretisation moves the stability boundary T* of the lookahead loop: spectral "
      "radius of one loop step's Jacobian over loop integrator x step x lookahead integrator x "
      "steps, against the analytic T* = 1/(alpha - a), confirmed by simulation; the paper's 0.5 "
      "against 0.53 explained; stability maps over (T, alpha) and (T, dt).";
  // Every search includes the pendulum (nonlinear): the lookahead and loop flags must build a
  // case of it, checked before anything is written (--sensitivity analytic used to fail after
  // three of four searches).
  description.validate = [](const lookahead::StudyOptions& options) {
    lookahead::ClosedLoopCase pendulum;
    pendulum.label = "pendulum T* search";
    pendulum.plant = std::make_shared<const lookahead::InvertedPendulumPlant>(1.0, 0.2);
    pendulum.reference = std::make_shared<const lookahead::ConstantReference>(
        lookahead::Vector::Constant(1, std::numbers::pi / 6));
    lookahead::ValidateCasesForFlags({lookahead::ApplyStudyOptions(pendulum, options)}, options);
  };
  return lookahead::RunStudy(argc, argv, description, lookahead::Run);
}
