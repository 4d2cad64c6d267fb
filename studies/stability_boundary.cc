// Stability boundary of the simulated loop (SPEC "Beyond the paper" item 1; paper Sec. II.D,
// Proposition 2, and Sec. III.A: "T = 0.5 ... undamped oscillations ... obtained for T = 0.53").
//
// Question: how do the loop integrator and its step dt, and the lookahead integrator and its
// step count, move the stability boundary T* away from the continuous-time T* = 1 / (alpha - a)?
// T* is where the spectral radius of one loop step's Jacobian R(dt J) crosses 1 (continuous
// loop: where max Re lambda(J) crosses 0), found on a T grid and refined with TOMS 748; each is
// checked by simulating the loop just below and just above it (the envelope growth rate
// changes sign). Position example (a, alpha) in {(-1, 1), (0.5, 5)}; pendulum at the constant
// target pi/6 for alpha in {1, 8, 20}; the paper's 0.5 against 0.53 attributed to loop step and
// lookahead step.
//
// Run:    stability_boundary [--out DIR] [--quick] [--loop-integrator NAME] [--dt DT]
//         [--lookahead-integrator NAME] [--lookahead-steps N] [--alpha A] [--rtol R --atol A]
//         (each given flag restricts the sweep to that value; --T and --preview do not apply:
//         T is searched, the target is constant)
// Writes: DIR/summary.json (boundaries, orders, explanation, map_timing, cases),
//         DIR/boundaries.csv, DIR/growth_rate_near_tstar.csv, DIR/stability_map.csv,
//         DIR/stability_map.{png,svg}, DIR/stability_map_dt.{png,svg},
//         DIR/tstar_vs_dt.{png,svg}, DIR/growth_rate_near_tstar.{png,svg}; a table on stdout.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <cstdio>
#include <future>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/closed_loop_case.h"
#include "common/progress_reporter.h"
#include "common/study_options.h"
#include "lookahead/analysis/boundary_search.h"
#include "lookahead/analysis/closed_loop_stability.h"
#include "lookahead/analysis/envelope_growth_rate.h"
#include "lookahead/analysis/parameter_grid.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/analysis/stability_map.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/simulation/closed_loop_simulator.h"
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
// lookahead steps; rows above this budget are not simulated (reported as skipped).
constexpr double kSimulationBudget = 4e7;

// One lookahead variant: an integrator with a step count, CVODES at a tolerance, or the exact
// LTI closed form.
struct LookaheadVariant {
  std::string name;  // "exact", "euler", "rk4", "cvodes-bdf"
  std::optional<int> steps;
  LookaheadSettings settings;
  int stages = 1;  // right-hand sides per step (cost estimate)
};

// One loop variant.
struct LoopVariant {
  LoopDiscretization loop;
  std::string name;  // "continuous", "euler", "rk4"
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
};

struct SimulationCheck {
  bool done = false;
  std::string note;
  double T_below = 0.0, rate_below = 0.0, predicted_below = 0.0;
  double T_above = 0.0, rate_above = 0.0, predicted_above = 0.0;
  bool confirmed = false;
};

struct BoundaryRow {
  PlantCase plant_case;
  LoopVariant loop;
  LookaheadVariant lookahead;
  std::vector<Crossing> crossings;
  double T_star_analytic = 0.0;
  std::vector<SimulationCheck> checks;  // one per crossing
};

LookaheadVariant MakeLookahead(const std::string& name, std::optional<int> steps,
                               const StudyOptions& options) {
  LookaheadVariant variant;
  variant.name = name;
  variant.steps = steps;
  if (name == "exact") {
    variant.settings.integrator.name = "rk4";
    variant.settings.derivative_method = "analytic";
    variant.stages = 0;
    return variant;
  }
  variant.settings.integrator.name = name;
  variant.settings.derivative_method = options.sensitivity.value_or("integrator");
  if (steps) variant.settings.integrator.step_count = *steps;
  if (!IsFixedStepIntegratorName(name)) {
    variant.settings.integrator.rtol = options.rtol.value_or(1e-10);
    variant.settings.integrator.atol = options.atol.value_or(1e-12);
    variant.stages = 0;  // not simulated: adaptive cost unknown in advance
  } else {
    variant.stages = name == "euler" ? 1 : 4;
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

std::string LoopLabel(const LoopVariant& v) {
  if (v.loop.scheme == LoopScheme::kContinuous) return "continuous";
  std::ostringstream text;
  text << v.name << " dt=" << v.loop.dt;
  return text.str();
}

std::string RowLabel(const BoundaryRow& row) {
  std::ostringstream text;
  text << row.plant_case.plant_name << " a=" << row.plant_case.a
       << " alpha=" << row.plant_case.alpha << " loop " << LoopLabel(row.loop) << " lookahead "
       << LookaheadLabel(row.lookahead);
  return text.str();
}

std::shared_ptr<ClosedLoopStabilityAnalyzer> MakeAnalyzer(const PlantCase& pc,
                                                          const LookaheadVariant& lookahead) {
  const Plant& plant = lookahead.name == "exact" ? static_cast<const Plant&>(*pc.linear_plant)
                                                 : *pc.plant;
  return std::make_shared<ClosedLoopStabilityAnalyzer>(plant, FindEquilibrium(plant, pc.target),
                                                       lookahead.settings);
}

// All crossings in T of the loop's indicator, given eigenvalues precomputed on the grid.
std::vector<Crossing> SearchT(ClosedLoopStabilityAnalyzer& analyzer, const LoopDiscretization& loop,
                              double alpha, const std::vector<double>& grid,
                              const std::vector<ComplexVector>& eigenvalues) {
  std::vector<double> values(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) values[i] = StabilityIndicator(loop, eigenvalues[i]);
  BoundarySearchOptions search;
  search.absolute_tolerance = kRootTolerance;
  return FindCrossingsFromSamples([&](double T) { return analyzer.Indicator(loop, T, alpha); },
                                  grid, values, search);
}

// Envelope growth rate of |y - r| of the simulated loop at horizon T, started from the
// equilibrium with x1 perturbed by `perturbation` (or from x0 = 0, u0 = 0 when from_zero).
double SimulatedGrowthRate(const PlantCase& pc, const LoopVariant& loop,
                           const LookaheadVariant& lookahead, double T, double t_final,
                           double t_fit_start, double perturbation, bool from_zero) {
  const Plant& plant = *pc.plant;
  const Equilibrium point = FindEquilibrium(plant, pc.target);
  const ConstantReference reference(pc.target);
  PredictorConfig config;
  config.horizon = T;
  config.lookahead = lookahead.settings.integrator;
  config.derivative_method = lookahead.settings.derivative_method;
  Predictor predictor(plant, config);
  ControllerConfig controller_config;
  controller_config.gain = GainSchedule(pc.alpha);
  NewtonFlowController controller(predictor, reference, controller_config);
  SimulationConfig simulation;
  simulation.t_final = t_final;
  simulation.loop.name = loop.name;
  simulation.loop.step_size = loop.loop.dt;
  simulation.output_step = std::max(loop.loop.dt, 0.01);
  Vector x0 = point.x;
  Vector u0 = point.u;
  if (from_zero) {
    x0.setZero();
    u0.setZero();
  } else {
    x0(0) += perturbation;
  }
  const SimulationResult result = Simulate(plant, controller, reference, x0, u0, simulation);
  std::vector<double> e(result.sample_count());
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = result.outputs(i, 0) - pc.target(0);
  return FitEnvelopeGrowth(result.time, e, t_fit_start).rate;
}

double SimulationCost(const LoopVariant& loop, const LookaheadVariant& lookahead, double t_final) {
  if (loop.loop.scheme == LoopScheme::kContinuous || lookahead.stages == 0) return std::numeric_limits<double>::infinity();
  const double loop_stages = loop.loop.scheme == LoopScheme::kEuler ? 1.0 : 4.0;
  return t_final / loop.loop.dt * loop_stages * (*lookahead.steps) * lookahead.stages;
}

SimulationCheck CheckBySimulation(const BoundaryRow& row, const Crossing& crossing,
                                  ClosedLoopStabilityAnalyzer& analyzer, double t_final) {
  SimulationCheck check;
  if (row.loop.loop.scheme == LoopScheme::kContinuous) {
    check.note = "not simulated: the continuous loop has no step";
    return check;
  }
  if (row.lookahead.name == "exact") {
    check.note = "not simulated: the exact lookahead is an analysis device";
    return check;
  }
  if (SimulationCost(row.loop, row.lookahead, t_final) > kSimulationBudget) {
    check.note = "not simulated: above the cost budget";
    return check;
  }
  const double T = crossing.location;
  check.T_below = T * (1.0 - kCheckOffset);
  check.T_above = T * (1.0 + kCheckOffset);
  const double t_start = t_final / 3.0;
  check.rate_below = SimulatedGrowthRate(row.plant_case, row.loop, row.lookahead, check.T_below,
                                         t_final, t_start, 1e-6, false);
  check.rate_above = SimulatedGrowthRate(row.plant_case, row.loop, row.lookahead, check.T_above,
                                         t_final, t_start, 1e-6, false);
  check.predicted_below = analyzer.GrowthRate(row.loop.loop, check.T_below, row.plant_case.alpha);
  check.predicted_above = analyzer.GrowthRate(row.loop.loop, check.T_above, row.plant_case.alpha);
  // The envelope's sign must change as the indicator's does across the crossing.
  const bool below_unstable = crossing.direction < 0;
  check.confirmed = (check.rate_below > 0.0) == below_unstable &&
                    (check.rate_above > 0.0) == !below_unstable;
  check.done = true;
  return check;
}

nlohmann::json CrossingsJson(const std::vector<Crossing>& crossings) {
  nlohmann::json list = nlohmann::json::array();
  for (const Crossing& c : crossings) list.push_back(c.location);
  return list;
}

nlohmann::json RowJson(const BoundaryRow& row) {
  nlohmann::json j;
  j["plant"] = row.plant_case.plant_name;
  j["a"] = row.plant_case.a;
  j["alpha"] = row.plant_case.alpha;
  j["loop_integrator"] = row.loop.name;
  j["dt"] = row.loop.loop.scheme == LoopScheme::kContinuous ? nlohmann::json(nullptr)
                                                            : nlohmann::json(row.loop.loop.dt);
  j["lookahead_integrator"] = row.lookahead.name;
  j["lookahead_steps"] =
      row.lookahead.steps ? nlohmann::json(*row.lookahead.steps) : nlohmann::json(nullptr);
  j["sensitivity_method"] = row.lookahead.settings.derivative_method;
  if (row.lookahead.name == "cvodes-bdf") {
    j["rtol"] = row.lookahead.settings.integrator.rtol;
    j["atol"] = row.lookahead.settings.integrator.atol;
  }
  j["T_star"] = CrossingsJson(row.crossings);
  j["crossing_directions"] = nlohmann::json::array();
  for (const Crossing& c : row.crossings) j["crossing_directions"].push_back(c.direction);
  j["T_star_analytic"] = row.T_star_analytic;
  j["T_star_minus_analytic"] =
      row.crossings.empty() ? nlohmann::json(nullptr)
                            : nlohmann::json(row.crossings.back().location - row.T_star_analytic);
  nlohmann::json checks = nlohmann::json::array();
  for (const SimulationCheck& c : row.checks) {
    nlohmann::json cj;
    if (!c.done) {
      cj["note"] = c.note;
    } else {
      cj = {{"T_below", c.T_below},       {"growth_rate_below", c.rate_below},
            {"predicted_below", c.predicted_below},
            {"T_above", c.T_above},       {"growth_rate_above", c.rate_above},
            {"predicted_above", c.predicted_above}, {"confirmed", c.confirmed}};
    }
    checks.push_back(cj);
  }
  j["simulation_checks"] = checks;
  return j;
}

// Least-squares slope of log|y| against log x over the points with |y| > floor.
std::optional<double> LogLogSlope(const std::vector<double>& x, const std::vector<double>& y,
                                  double floor, int* used) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(y[i]) || std::abs(y[i]) <= floor) continue;
    const double lx = std::log(x[i]), ly = std::log(std::abs(y[i]));
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++n;
  }
  if (used) *used = n;
  if (n < 2) return std::nullopt;
  return (sxy - sx * sy / n) / (sxx - sx * sx / n);
}

int Run(const StudyOptions& options) {
  const bool quick = options.quick;
  const auto study_start = std::chrono::steady_clock::now();

  // --- The sweep sets, restricted by the flags.
  std::vector<double> dts = quick ? std::vector<double>{0.01, 0.005}
                                  : std::vector<double>{0.1, 0.05, 0.01, 0.005, 0.001};
  if (options.dt) dts = {*options.dt};
  std::vector<LoopVariant> loops;
  const std::vector<std::string> loop_names =
      options.loop_integrator ? std::vector<std::string>{*options.loop_integrator}
                              : std::vector<std::string>{"continuous", "euler", "rk4"};
  for (const std::string& name : loop_names) {
    const LoopScheme scheme =
        name == "continuous" ? LoopScheme::kContinuous : LoopSchemeForIntegrator(name);
    if (scheme == LoopScheme::kContinuous) {
      loops.push_back({{LoopScheme::kContinuous, 0.0}, "continuous"});
    } else {
      for (double dt : dts) loops.push_back({{scheme, dt}, name});
    }
  }
  if (quick && !options.loop_integrator) {
    loops.erase(std::remove_if(loops.begin(), loops.end(),
                               [](const LoopVariant& l) {
                                 return l.name == "rk4" && l.loop.dt != 0.01;
                               }),
                loops.end());
  }
  std::vector<LookaheadVariant> lookaheads;
  {
    std::vector<int> steps = quick ? std::vector<int>{100} : std::vector<int>{10, 100, 1000};
    if (options.lookahead_steps) steps = {*options.lookahead_steps};
    std::vector<std::string> names =
        options.lookahead_integrator
            ? std::vector<std::string>{*options.lookahead_integrator}
            : (quick ? std::vector<std::string>{"exact", "euler"}
                     : std::vector<std::string>{"exact", "euler", "rk4", "cvodes-bdf"});
    for (const std::string& name : names) {
      if (name == "exact" || !IsFixedStepIntegratorName(name)) {
        lookaheads.push_back(MakeLookahead(name, std::nullopt, options));
      } else {
        for (int s : steps) lookaheads.push_back(MakeLookahead(name, s, options));
      }
    }
  }
  std::vector<std::pair<double, double>> position_cases =
      quick ? std::vector<std::pair<double, double>>{{-1.0, 1.0}}
            : std::vector<std::pair<double, double>>{{-1.0, 1.0}, {0.5, 5.0}};
  if (options.alpha) {
    for (auto& c : position_cases) c.second = *options.alpha;
  }
  std::vector<double> pendulum_alphas = quick ? std::vector<double>{1.0}
                                              : std::vector<double>{1.0, 8.0, 20.0};
  if (options.alpha) pendulum_alphas = {*options.alpha};

  // T grid of the searches: log-spaced, dense enough that no two crossings share a cell.
  const std::vector<double> T_grid = LogGrid(0.02, 10.0, quick ? 120 : 240);
  const double check_t_final = quick ? 40.0 : 60.0;

  std::vector<PlantCase> plant_cases;
  for (const auto& [a, alpha] : position_cases) {
    PlantCase pc;
    pc.plant_name = "position-with-drag";
    pc.a = a;
    pc.alpha = alpha;
    auto plant = std::make_shared<LtiPlant>(MakePositionWithDrag(a, 2.0));
    pc.plant = plant;
    pc.linear_plant = plant;
    pc.target = Vector::Zero(1);
    plant_cases.push_back(pc);
  }
  {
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
    for (double alpha : pendulum_alphas) {
      PlantCase pc;
      pc.plant_name = "inverted-pendulum";
      pc.a = pendulum->a();
      pc.alpha = alpha;
      pc.plant = pendulum;
      pc.linear_plant = linear;
      pc.target = Vector::Constant(1, r);
      plant_cases.push_back(pc);
    }
  }

  // --- Boundaries: per (plant case, lookahead) the eigenvalues on the T grid once, then every
  // loop's indicator from them; refinement calls the analyzer at new T.
  std::vector<BoundaryRow> rows;
  struct Job {
    PlantCase pc;
    LookaheadVariant lookahead;
    std::vector<LoopVariant> loops;
  };
  std::vector<Job> jobs;
  for (const PlantCase& pc : plant_cases) {
    if (pc.plant_name == "position-with-drag") {
      for (const LookaheadVariant& la : lookaheads) jobs.push_back({pc, la, loops});
    } else {
      // Pendulum: the paper's loop and the continuous limit, with the paper's lookahead and RK4.
      std::vector<LoopVariant> pendulum_loops = {{{LoopScheme::kContinuous, 0.0}, "continuous"},
                                                 {{LoopScheme::kEuler, 0.01}, "euler"}};
      if (!quick) pendulum_loops.push_back({{LoopScheme::kRungeKutta4, 0.01}, "rk4"});
      std::vector<LookaheadVariant> pendulum_lookaheads = {MakeLookahead("exact", {}, options),
                                                           MakeLookahead("euler", 100, options)};
      if (!quick) pendulum_lookaheads.push_back(MakeLookahead("rk4", 100, options));
      for (const LookaheadVariant& la : pendulum_lookaheads) jobs.push_back({pc, la, pendulum_loops});
    }
  }
  {
    ProgressReporter progress(kStudy, "boundary searches", static_cast<long long>(jobs.size()));
    for (const Job& job : jobs) {
      auto analyzer = MakeAnalyzer(job.pc, job.lookahead);
      std::vector<ComplexVector> eigenvalues(T_grid.size());
      for (std::size_t i = 0; i < T_grid.size(); ++i) {
        eigenvalues[i] = analyzer->JacobianEigenvalues(T_grid[i], job.pc.alpha);
      }
      // T*_analytic: Proposition 2 for the position example; the continuous loop with the
      // exact lookahead of the linearisation for the pendulum (searched, first crossing).
      double analytic = 0.0;
      if (job.pc.plant_name == "position-with-drag") {
        analytic = PositionExampleCriticalHorizon(job.pc.a, job.pc.alpha);
      } else {
        auto exact = MakeAnalyzer(job.pc, MakeLookahead("exact", {}, options));
        const auto crossings = FindCrossings(
            [&](double T) { return exact->SpectralAbscissa(T, job.pc.alpha); }, T_grid,
            BoundarySearchOptions{kRootTolerance, 0.0, 200});
        analytic = crossings.empty() ? std::nan("") : crossings.back().location;
      }
      for (const LoopVariant& loop : job.loops) {
        if (job.lookahead.name == "cvodes-bdf" && loop.loop.scheme != LoopScheme::kContinuous &&
            loop.loop.dt != 0.01 && loop.loop.dt != 0.001) {
          continue;  // CVODES lookahead rows: the continuous loop and two steps suffice
        }
        BoundaryRow row{job.pc, loop, job.lookahead, {}, analytic, {}};
        row.crossings = SearchT(*analyzer, loop.loop, job.pc.alpha, T_grid, eigenvalues);
        rows.push_back(row);
      }
      progress.Advance();
    }
  }

  // --- Confirm each crossing by simulation just below and above (in parallel).
  {
    std::vector<std::pair<std::size_t, std::size_t>> tasks;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      rows[r].checks.resize(rows[r].crossings.size());
      for (std::size_t c = 0; c < rows[r].crossings.size(); ++c) tasks.push_back({r, c});
    }
    ProgressReporter progress(kStudy, "confirming simulations",
                              static_cast<long long>(tasks.size()));
    std::atomic<std::size_t> next{0};
    std::atomic<long long> done{0};
    std::exception_ptr error;
    std::mutex mutex;
    auto worker = [&]() {
      for (std::size_t i = next++; i < tasks.size(); i = next++) {
        try {
          BoundaryRow& row = rows[tasks[i].first];
          auto analyzer = MakeAnalyzer(row.plant_case, row.lookahead);
          row.checks[tasks[i].second] =
              CheckBySimulation(row, row.crossings[tasks[i].second], *analyzer, check_t_final);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = std::current_exception();
        }
        ++done;
      }
    };
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
    while (done.load() < static_cast<long long>(tasks.size())) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      progress.Update(done.load());
    }
    for (auto& t : pool) t.join();
    progress.Finish();
    if (error) std::rethrow_exception(error);
  }

  // --- Orders of T*(dt) - T*_analytic (and - T*_continuous of the same lookahead) in dt.
  nlohmann::json orders = nlohmann::json::array();
  auto find_row = [&](const PlantCase& pc, const std::string& loop_name, double dt,
                      const std::string& lookahead_label) -> const BoundaryRow* {
    for (const BoundaryRow& row : rows) {
      if (row.plant_case.plant_name == pc.plant_name && row.plant_case.a == pc.a &&
          row.plant_case.alpha == pc.alpha && row.loop.name == loop_name &&
          (loop_name == "continuous" || row.loop.loop.dt == dt) &&
          LookaheadLabel(row.lookahead) == lookahead_label)
        return &row;
    }
    return nullptr;
  };
  // Differences below this are rounding of the root (tolerance 1e-12): left out of the fits.
  constexpr double kDifferenceFloor = 1e-10;
  struct OrderSeries {
    std::string label;
    std::vector<double> dt, difference;
    double a, alpha;
  };
  std::vector<OrderSeries> order_series;
  for (const PlantCase& pc : plant_cases) {
    if (pc.plant_name != "position-with-drag") continue;
    for (const std::string loop_name : {"euler", "rk4"}) {
      for (const LookaheadVariant& la : lookaheads) {
        const std::string la_label = LookaheadLabel(la);
        std::vector<double> x, y, y_cont;
        const BoundaryRow* continuous = find_row(pc, "continuous", 0.0, la_label);
        for (double dt : dts) {
          const BoundaryRow* row = find_row(pc, loop_name, dt, la_label);
          if (!row || row->crossings.empty()) continue;
          x.push_back(dt);
          y.push_back(row->crossings.back().location - row->T_star_analytic);
          y_cont.push_back(continuous && !continuous->crossings.empty()
                               ? row->crossings.back().location -
                                     continuous->crossings.back().location
                               : std::nan(""));
        }
        if (x.size() < 2) continue;
        int used = 0, used_cont = 0;
        const auto slope = LogLogSlope(x, y, kDifferenceFloor, &used);
        const auto slope_cont = LogLogSlope(x, y_cont, kDifferenceFloor, &used_cont);
        nlohmann::json o;
        o["plant"] = pc.plant_name;
        o["a"] = pc.a;
        o["alpha"] = pc.alpha;
        o["loop_integrator"] = loop_name;
        o["lookahead"] = la_label;
        o["dt"] = x;
        o["T_star_minus_analytic"] = y;
        o["T_star_minus_continuous_loop"] = y_cont;
        o["order_vs_analytic"] = slope ? nlohmann::json(*slope) : nlohmann::json(nullptr);
        o["points_vs_analytic"] = used;
        o["order_vs_continuous_loop"] =
            slope_cont ? nlohmann::json(*slope_cont) : nlohmann::json(nullptr);
        o["points_vs_continuous_loop"] = used_cont;
        orders.push_back(o);
        std::ostringstream label;
        label << loop_name << " loop, " << la_label << " lookahead";
        order_series.push_back({label.str(), x, y, pc.a, pc.alpha});
      }
    }
  }

  // --- The paper's 0.5 against 0.53 (a = -1, alpha = 1).
  PlantCase paper_case = plant_cases.front();
  nlohmann::json explanation;
  std::string explanation_text;
  double T_paper_discrete = std::nan("");
  {
    paper_case.a = -1.0;
    paper_case.alpha = 1.0;
    auto plant = std::make_shared<LtiPlant>(MakePositionWithDrag(-1.0, 2.0));
    paper_case.plant = plant;
    paper_case.linear_plant = plant;
    const LookaheadVariant exact = MakeLookahead("exact", {}, options);
    const LookaheadVariant euler100 = MakeLookahead("euler", 100, options);
    const LoopDiscretization continuous{LoopScheme::kContinuous, 0.0};
    const LoopDiscretization euler_loop{LoopScheme::kEuler, 0.01};
    auto boundary = [&](const LookaheadVariant& la, const LoopDiscretization& loop) {
      auto analyzer = MakeAnalyzer(paper_case, la);
      const auto crossings = FindCrossings(
          [&](double T) { return analyzer->Indicator(loop, T, 1.0); }, T_grid,
          BoundarySearchOptions{kRootTolerance, 0.0, 200});
      return crossings.empty() ? std::nan("") : crossings.back().location;
    };
    const double t1 = boundary(exact, continuous);
    const double t2 = boundary(euler100, continuous);
    const double t3 = boundary(exact, euler_loop);
    const double t4 = boundary(euler100, euler_loop);
    T_paper_discrete = t4;
    const double loop_shift = t3 - t1, lookahead_shift = t2 - t1, total = t4 - t1;
    const double interaction = total - loop_shift - lookahead_shift;

    // What a 30 s run shows: the T where the envelope growth rate of the paper's run (x0 = 0,
    // u0 = 0, ramp r = 2) over [5, 30] s is zero, and the growth near T*.
    const LoopVariant paper_loop{euler_loop, "euler"};
    auto run_rate = [&](double T) {
      return SimulatedGrowthRate(paper_case, paper_loop, euler100, T, 30.0, 5.0, 0.0, true);
    };
    BoundarySearchOptions loose;
    loose.absolute_tolerance = 1e-6;  // each evaluation is a 30 s simulation
    const auto run_crossings = FindCrossings(run_rate, LinearGrid(0.45, 0.6, quick ? 4 : 7), loose);
    const double T_run_zero = run_crossings.empty() ? std::nan("") : run_crossings.back().location;
    const double rate_05 = run_rate(0.5), rate_053 = run_rate(0.53);
    auto analyzer = MakeAnalyzer(paper_case, euler100);
    const double predicted_05 = analyzer->GrowthRate(euler_loop, 0.5, 1.0);
    const double predicted_053 = analyzer->GrowthRate(euler_loop, 0.53, 1.0);

    explanation = {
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
    explanation_text = buffer;
    explanation["text"] = explanation_text;
  }

  // --- Growth rate against T near T* (paper loop): predicted ln(rho)/dt and simulated.
  CsvTable growth_csv({"T", "predicted_growth_rate", "simulated_growth_rate_perturbed",
                       "simulated_growth_rate_30s_from_rest"});
  std::vector<double> growth_T, growth_predicted, growth_sim, growth_run;
  {
    const LookaheadVariant euler100 = MakeLookahead("euler", 100, options);
    const LoopVariant paper_loop{{LoopScheme::kEuler, 0.01}, "euler"};
    auto analyzer = MakeAnalyzer(paper_case, euler100);
    const std::vector<double> dense = LinearGrid(0.42, 0.62, 81);
    for (double T : dense) {
      growth_T.push_back(T);
      growth_predicted.push_back(analyzer->GrowthRate(paper_loop.loop, T, 1.0));
    }
    const std::vector<double> sampled = LinearGrid(0.44, 0.60, quick ? 5 : 17);
    std::vector<double> sim(sampled.size()), run(sampled.size());
    std::vector<std::future<void>> futures;
    for (std::size_t i = 0; i < sampled.size(); ++i) {
      futures.push_back(std::async(std::launch::async, [&, i]() {
        sim[i] = SimulatedGrowthRate(paper_case, paper_loop, euler100, sampled[i], 60.0, 20.0,
                                     1e-6, false);
        run[i] = SimulatedGrowthRate(paper_case, paper_loop, euler100, sampled[i], 30.0, 5.0, 0.0,
                                     true);
      }));
      if (futures.size() >= 2) {
        for (auto& f : futures) f.get();
        futures.clear();
      }
    }
    for (auto& f : futures) f.get();
    for (std::size_t i = 0; i < sampled.size(); ++i) {
      growth_csv.AddRow({sampled[i], analyzer->GrowthRate(paper_loop.loop, sampled[i], 1.0),
                         sim[i], run[i]});
    }
    growth_sim = sim;
    growth_run = run;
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
  }
  growth_csv.WriteCsv(options.out / "growth_rate_near_tstar.csv");

  // --- Stability maps of the paper's loop (a = -1): (T, alpha) and (T, dt).
  nlohmann::json map_timing;
  {
    const int size = quick ? 40 : 400;
    const std::vector<double> T_axis = LinearGrid(0.02, 1.5, size);
    const std::vector<double> alpha_axis = LinearGrid(0.2, 10.0, size);
    const LookaheadVariant euler100 = MakeLookahead("euler", 100, options);
    const LoopDiscretization paper_loop{LoopScheme::kEuler, 0.01};
    auto prototype = MakeAnalyzer(paper_case, euler100);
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
    const std::size_t stride = quick ? 1 : 4;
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

    // (T, dt) at alpha = 1: the growth rate per unit time ln(rho)/dt (dt on a log10 axis).
    const std::vector<double> log_dt = LinearGrid(-3.0, -1.0, quick ? 20 : 100);
    const std::vector<double> T_axis_dt = LinearGrid(0.3, 0.8, quick ? 40 : 200);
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

  // --- T* against dt (log-log).
  {
    MultiPanelFigure figure;
    figure.title = "|T*(dt) - T*_analytic| against the loop step (position example); the lookahead "
                   "variants coincide: the loop step sets the shift (Euler ~ dt, RK4 ~ dt^5)";
    for (const PlantCase& pc : plant_cases) {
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

  // --- Outputs.
  CsvTable csv({"plant", "a", "alpha", "loop_integrator", "dt", "lookahead_integrator",
                "lookahead_steps", "crossing", "T_star", "direction", "T_star_analytic",
                "sim_rate_below", "sim_rate_above", "confirmed"});
  JsonSummary summary(kStudy, options.command_line);
  nlohmann::json boundaries = nlohmann::json::array();
  int confirmed = 0, checked = 0;
  for (const BoundaryRow& row : rows) {
    nlohmann::json j = RowJson(row);
    boundaries.push_back(j);
    nlohmann::json case_json;
    case_json["label"] = RowLabel(row);
    case_json["params"] = {{"plant", j["plant"]},
                           {"a", j["a"]},
                           {"alpha", j["alpha"]},
                           {"loop_integrator", j["loop_integrator"]},
                           {"dt", j["dt"]},
                           {"lookahead_integrator", j["lookahead_integrator"]},
                           {"lookahead_steps", j["lookahead_steps"]},
                           {"sensitivity_method", j["sensitivity_method"]}};
    case_json["metrics"] = {{"T_star", j["T_star"]},
                            {"T_star_analytic", j["T_star_analytic"]},
                            {"T_star_minus_analytic", j["T_star_minus_analytic"]},
                            {"simulation_checks", j["simulation_checks"]}};
    summary.AddCase(case_json);
    for (std::size_t c = 0; c < row.crossings.size(); ++c) {
      const SimulationCheck& check = row.checks[c];
      if (check.done) {
        ++checked;
        confirmed += check.confirmed ? 1 : 0;
      }
      csv.AddMixedRow({row.plant_case.plant_name, row.plant_case.a, row.plant_case.alpha,
                       row.loop.name,
                       row.loop.loop.scheme == LoopScheme::kContinuous ? std::nan("")
                                                                        : row.loop.loop.dt,
                       row.lookahead.name,
                       row.lookahead.steps ? static_cast<double>(*row.lookahead.steps)
                                           : std::nan(""),
                       static_cast<double>(c), row.crossings[c].location,
                       static_cast<double>(row.crossings[c].direction), row.T_star_analytic,
                       check.done ? check.rate_below : std::nan(""),
                       check.done ? check.rate_above : std::nan(""),
                       check.done ? std::string(check.confirmed ? "yes" : "NO")
                                  : std::string("skipped")});
    }
  }
  csv.WriteCsv(options.out / "boundaries.csv");
  summary.root()["options"] = options.ToJson();
  summary.root()["boundaries"] = boundaries;
  summary.root()["orders"] = orders;
  summary.root()["explanation"] = explanation;
  summary.root()["map_timing"] = map_timing;
  summary.root()["root_tolerance"] = kRootTolerance;
  summary.root()["simulation_checks"] = {{"checked", checked}, {"confirmed", confirmed}};
  summary.root()["T_grid"] = {{"min", T_grid.front()}, {"max", T_grid.back()},
                              {"points", T_grid.size()}, {"spacing", "logarithmic"}};
  summary.root()["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - study_start).count();
  summary.Write(options.out / "summary.json");

  // --- Stdout.
  std::printf("%-20s %5s %5s %-16s %-16s %-28s %12s %9s\n", "plant", "a", "alpha", "loop",
              "lookahead", "T* (all crossings)", "T*_analytic", "sim");
  for (const BoundaryRow& row : rows) {
    std::ostringstream crossings;
    for (std::size_t c = 0; c < row.crossings.size(); ++c) {
      if (c) crossings << ", ";
      char b[32];
      std::snprintf(b, sizeof b, "%.6f", row.crossings[c].location);
      crossings << b;
    }
    std::string sim = "-";
    for (const SimulationCheck& check : row.checks) {
      if (check.done) sim = check.confirmed ? "ok" : "FAILED";
    }
    std::printf("%-20s %5g %5g %-16s %-16s %-28s %12.6f %9s\n",
                row.plant_case.plant_name.c_str(), row.plant_case.a, row.plant_case.alpha,
                LoopLabel(row.loop).c_str(), LookaheadLabel(row.lookahead).c_str(),
                crossings.str().c_str(), row.T_star_analytic, sim.c_str());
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
  std::printf("\nSimulation checks: %d of %d crossings confirmed (envelope growth changes sign "
              "at T*(1 -+ %g)).\n", confirmed, checked, kCheckOffset);
  std::printf("Map %dx%d: %.3f s on %d threads (%.0f points/s).\n",
              map_timing["grid"][0].get<int>(), map_timing["grid"][1].get<int>(),
              map_timing["seconds"].get<double>(), map_timing["threads"].get<int>(),
              map_timing["points_per_second"].get<double>());
  std::printf("\n%s\n", explanation_text.c_str());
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
