// Performance study: is the toolkit far faster than the paper's MATLAB scripts and as
// fast as hand-written C++?
//
// Measured with Google Benchmark, each benchmark repeated (--repetitions, default 7) with the
// repetitions of all benchmarks randomly interleaved, so that a change in the machine's load
// falls on every benchmark alike; every number quoted is the median over the repetitions of the
// mean CPU time per iteration (the machine may be shared; the wall-clock medians are written
// beside them, and the all-threads map is timed by the wall clock).
//   - lookahead: one Predictor::Predict (g and dg/du, no dg/dx) for every integrator and
//     derivative method, on the inverted pendulum (T = 0.15) and a seeded random 4-state,
//     2-input LTI plant (T = 0.15); fixed-step schemes take 100 steps, adaptive ones rtol 1e-8,
//     atol 1e-10.
//   - case: the whole pendulum_sine case T = 0.15, alpha = 20 (Euler loop dt = 0.01 to 35 s,
//     Euler lookahead with 100 steps, exact discrete sensitivity), built and run through the
//     library (Predictor + NewtonFlowController + Simulate, recording only the two ends; and
//     ClosedLoopSystem + EulerIntegrator), and the hand-fused baseline of the same arithmetic
//     (studies/tools/common/pendulum_sine_benchmark_case.h); the same with an RK4 lookahead.
//     ratio_to_fused = toolkit median / fused median, from the same run. Before timing, the
//     toolkit's and the baseline's trajectories are compared at every loop step.
//   - map: the kernel of a (T, alpha) stability map of the position example (Eq. 26, a = -1):
//     per point one Predict of dg/du and dg/dx (Euler lookahead, 100 steps) and the eigenvalues
//     of I + dt J, J = [[A, B], [-alpha (dg/du)^{-1} dg/dx, -alpha]]; one thread and std::thread
//     over all cores; points per second.
//   - expression: the same lookahead (g and dg/du, T = 0.15, 100 steps, Euler and RK4) on the
//     pendulum written as an expression plant (lookahead::expression, when built; the evaluator
//     compiled, the tape, and muParser with Euler);
//     ratio_expression_to_compiled = the compiled evaluator's Euler median / the compiled
//     InvertedPendulumPlant's (target <= 1.2); the tape's as ratio_tape_to_compiled_euler.
//   - cvodes: the cvodes-bdf lookahead of the pendulum at rtol 1e-6, 1e-8, 1e-10 (atol =
//     rtol / 100), solver memory reused, beside a direct CVODES call written here with the same
//     settings (forward sensitivity of dx/du alone, as Predict without dg/dx, staggered,
//     CVodeReInit / CVodeSensReInit);
//     ratio_to_raw_cvodes = toolkit median / raw median.
// Run:    performance [--quick] [--out DIR] [--repetitions N] [--min-time SECONDS]
// Writes: DIR/summary.json (machine, settings, every benchmark as a case, ratio_to_fused,
//         ratio_to_fused_rk4, ratio_to_raw_cvodes, ratio_expression_to_compiled,
//         ratios_of_fastest_repetitions,
//         lookahead_timings, map_points_per_second,
//         cvodes rows, targets, checks), DIR/lookahead_timings.csv, DIR/table.md (the README
//         table) and the same table on stdout.
#include <benchmark/benchmark.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "tools/common/pendulum_sine_benchmark_case.h"
#include "common/study_options.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/integrators/euler_integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/io/atomic_file.h"
#include "lookahead/io/csv_table.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_system.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#if LOOKAHEAD_HAVE_EXPRESSIONS
#include "lookahead/expression/expression_plant.h"
#include "tools/performance_controller_step.h"
#endif

namespace {

using lookahead::IntegratorConfig;
using lookahead::Matrix;
using lookahead::PendulumSineBenchmarkCase;
using lookahead::Predictor;
using lookahead::PredictorConfig;
using lookahead::Vector;

constexpr const char* kStudy = "performance";
constexpr double kLookaheadHorizon = 0.15;
constexpr int kFixedSteps = 100;
constexpr unsigned kLtiSeed = 7u;
constexpr double kTargetRatioToFused = 1.25;
constexpr double kTargetRatioToRawCvodes = 1.2;
constexpr double kTargetRatioExpressionToCompiled = 1.2;
constexpr std::array<double, 3> kCvodesTolerances{1e-6, 1e-8, 1e-10};
// Position example of the stability map (paper Eq. 26 with the position_ramp drag a = -1).
constexpr double kMapDrag = -1.0;
constexpr double kMapRampSlope = 2.0;
constexpr double kMapLoopStep = 0.01;

// ---------------------------------------------------------------------------------------------
// Machine description.

std::string CpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string model = line.substr(colon + 1);
        model.erase(0, model.find_first_not_of(' '));
        return model;
      }
    }
  }
  return "unknown";
}

std::string LoadAverage() {
  std::ifstream file("/proc/loadavg");
  std::string one, five, fifteen;
  file >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

// ---------------------------------------------------------------------------------------------
// Collects every repetition of every benchmark (wall time per iteration and counters).

struct Measurement {
  std::vector<double> nanoseconds;      // CPU time per iteration, one per repetition
  std::vector<double> wall_nanoseconds; // wall time per iteration, one per repetition
  std::map<std::string, double> counters;  // from the last repetition
  long long iterations = 0;               // of the last repetition
};

class CollectingReporter final : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context& /*context*/) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration) continue;
      if (run.error_occurred) {
        errors_.push_back(run.run_name.function_name + ": " + run.error_message);
        continue;
      }
      Measurement& m = measurements_[run.run_name.function_name];
      // Time per iteration in nanoseconds (all benchmarks use the default unit, ns).
      m.nanoseconds.push_back(run.GetAdjustedCPUTime());
      m.wall_nanoseconds.push_back(run.GetAdjustedRealTime());
      m.iterations = run.iterations;
      for (const auto& [name, counter] : run.counters) m.counters[name] = counter.value;
      if (++reported_ % 20 == 0) std::cerr << reported_ << " runs measured\n";
    }
  }

  const std::map<std::string, Measurement>& measurements() const { return measurements_; }
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::map<std::string, Measurement> measurements_;
  std::vector<std::string> errors_;
  int reported_ = 0;
};

double Median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  return values.size() % 2 == 1 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

// ---------------------------------------------------------------------------------------------
// Lookahead evaluations.

struct LookaheadBenchmark {
  std::string plant;   // "pendulum" or "lti4"
  std::string integrator;
  std::string method;  // derivative method
  std::string Name() const { return "lookahead/" + plant + "/" + integrator + "/" + method; }
};

std::shared_ptr<const lookahead::Plant> MakeBenchmarkPlant(const std::string& name) {
  if (name == "pendulum") return std::make_shared<lookahead::InvertedPendulumPlant>(1.0, 0.2);
#if LOOKAHEAD_HAVE_EXPRESSIONS
  if (name == "pendulum-expression" || name == "pendulum-muparser" ||
      name == "pendulum-compiled") {  // as text
    lookahead::ExpressionPlantSpec spec;
    spec.evaluator = name == "pendulum-expression" ? "tape"
                     : name == "pendulum-muparser" ? "muparser"
                                                   : "compiled";
    spec.states = {"x1", "x2"};
    spec.inputs = {"u1"};
    spec.parameters = {{"a", 1.0}, {"b", 0.2}};
    spec.f = {"x2", "a*sin(x1) - b*x2 + u1"};
    spec.h = {"x1"};
    return lookahead::MakeExpressionPlant(spec);
  }
#endif
  return std::make_shared<lookahead::LtiPlant>(lookahead::MakeRandomStableLti(4, 2, kLtiSeed));
}

Vector BenchmarkState(int n) {
  Vector x(n);
  for (int i = 0; i < n; ++i) x(i) = (i % 2 == 0 ? 0.3 : -0.2) / (1 + i / 2);
  return x;
}
Vector BenchmarkInput(int k) {
  Vector u(k);
  for (int j = 0; j < k; ++j) u(j) = j % 2 == 0 ? 0.4 : -0.1;
  return u;
}

PredictorConfig LookaheadConfig(const std::string& integrator, const std::string& method,
                                double rtol = 1e-8, double atol = 1e-10) {
  PredictorConfig config;
  config.horizon = kLookaheadHorizon;
  config.lookahead.name = integrator;
  if (lookahead::IsFixedStepIntegratorName(integrator)) config.lookahead.step_count = kFixedSteps;
  config.lookahead.rtol = rtol;
  config.lookahead.atol = atol;
  config.derivative_method = method;
  return config;
}

void RunLookahead(benchmark::State& state, const LookaheadBenchmark& spec) {
  const auto plant = MakeBenchmarkPlant(spec.plant);
  // The analytic method uses no integrator ("none"); its config keeps the default name.
  const std::string integrator = spec.integrator == "none" ? "rk4" : spec.integrator;
  Predictor predictor(*plant, LookaheadConfig(integrator, spec.method));
  const Vector x = BenchmarkState(plant->state_dimension());
  const Vector u = BenchmarkInput(plant->input_dimension());
  predictor.Predict(0.0, x, u, false);  // sizes any first-use scratch
  predictor.ResetLookaheadStatistics();
  for (auto _ : state) {
    const lookahead::Prediction& prediction = predictor.Predict(0.0, x, u, false);
    benchmark::DoNotOptimize(prediction.g.data());
    benchmark::DoNotOptimize(prediction.dg_du.data());
    benchmark::ClobberMemory();
  }
  const lookahead::IntegratorStatistics& statistics = predictor.lookahead_statistics();
  const double evaluations = static_cast<double>(state.iterations());
  state.counters["integrator_calls"] = static_cast<double>(statistics.calls) / evaluations;
  state.counters["internal_steps"] = static_cast<double>(statistics.steps) / evaluations;
  state.counters["rhs_evaluations"] = static_cast<double>(statistics.rhs_evaluations) / evaluations;
}

// ---------------------------------------------------------------------------------------------
// The whole pendulum_sine case.

PendulumSineBenchmarkCase PaperCase(const std::string& lookahead_name) {
  PendulumSineBenchmarkCase c;
  c.lookahead = lookahead_name;
  return c;
}

void RunToolkitCase(benchmark::State& state, const std::string& lookahead_name) {
  const PendulumSineBenchmarkCase c = PaperCase(lookahead_name);
  for (auto _ : state) {
    lookahead::SimulationResult result = lookahead::RunToolkitPendulumSine(c, c.t_final);
    benchmark::DoNotOptimize(result.states.data());
  }
}

// ClosedLoopSystem + EulerIntegrator: the loop without Simulate's recording and checks.
void RunClosedLoopSystemCase(benchmark::State& state) {
  const PendulumSineBenchmarkCase c = PaperCase("euler");
  for (auto _ : state) {
    const lookahead::InvertedPendulumPlant plant(c.a, c.b);
    const lookahead::SinusoidReference reference(Vector::Constant(1, c.r_offset),
                                                 Vector::Constant(1, c.r_amplitude), c.omega);
    PredictorConfig config;
    config.horizon = c.T;
    config.lookahead.name = "euler";
    config.lookahead.step_count = c.lookahead_steps;
    Predictor predictor(plant, config);
    lookahead::ControllerConfig controller_config;
    controller_config.gain = lookahead::GainSchedule(c.alpha);
    lookahead::NewtonFlowController controller(predictor, reference, controller_config);
    const lookahead::ClosedLoopSystem system(controller);
    lookahead::FixedStepSettings settings;
    settings.step_count = c.LoopSteps();
    lookahead::EulerIntegrator loop(settings);
    Vector z = Vector::Zero(3);
    loop.Advance(system, 0.0, c.t_final, Vector(0), z);
    benchmark::DoNotOptimize(z.data());
  }
}

void RunFusedCase(benchmark::State& state, const std::string& lookahead_name) {
  const PendulumSineBenchmarkCase c = PaperCase(lookahead_name);
  for (auto _ : state) {
    std::array<double, 3> z = lookahead::RunFusedPendulumSine(c);
    benchmark::DoNotOptimize(z.data());
  }
}

// Largest |toolkit - fused| over every loop step and component of z (Simulate recording every
// step), and the final toolkit z.
struct TrajectoryCheck {
  double max_abs_difference = 0.0;
  std::array<double, 3> final_z{};
  std::size_t samples = 0;
};

TrajectoryCheck CompareTrajectories(const std::string& lookahead_name) {
  const PendulumSineBenchmarkCase c = PaperCase(lookahead_name);
  std::vector<double> fused;
  lookahead::RunFusedPendulumSine(c, &fused);
  const lookahead::SimulationResult toolkit = lookahead::RunToolkitPendulumSine(c, c.dt);
  TrajectoryCheck check;
  check.samples = toolkit.sample_count();
  if (check.samples * 3 != fused.size()) {
    throw std::runtime_error("toolkit and fused runs of " + lookahead_name +
                             " recorded different sample counts");
  }
  for (std::size_t i = 0; i < check.samples; ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    const std::array<double, 3> z{toolkit.states(row, 0), toolkit.states(row, 1),
                                  toolkit.inputs(row, 0)};
    for (int j = 0; j < 3; ++j) {
      check.max_abs_difference =
          std::max(check.max_abs_difference, std::abs(z[static_cast<std::size_t>(j)] -
                                                      fused[3 * i + static_cast<std::size_t>(j)]));
    }
    if (i + 1 == check.samples) check.final_z = z;
  }
  return check;
}

// ---------------------------------------------------------------------------------------------
// The stability-map kernel.

struct MapGrid {
  std::vector<double> horizons;
  std::vector<double> gains;
  std::size_t points() const { return horizons.size() * gains.size(); }
};

MapGrid MakeMapGrid(bool quick) {
  const int rows = quick ? 8 : 40;
  const int columns = quick ? 8 : 40;
  MapGrid grid;
  for (int i = 0; i < rows; ++i) grid.horizons.push_back(0.05 + 1.95 * i / (rows - 1));
  for (int j = 0; j < columns; ++j) grid.gains.push_back(1.0 + 39.0 * j / (columns - 1));
  return grid;
}

// The points of rows first, first + stride, ... : per row one Predictor (its horizon is T), per
// point one Predict of dg/du, dg/dx and the spectral radius of the Euler loop's Jacobian
// I + dt J. Returns the number of points with spectral radius < 1.
long MapRows(const lookahead::LtiPlant& plant, const MapGrid& grid, std::size_t first,
             std::size_t stride) {
  const Eigen::Matrix2d A = plant.A();
  const Eigen::Vector2d B = plant.B();
  const Vector x0 = Vector::Zero(2);
  const Vector u0 = Vector::Zero(1);
  long stable = 0;
  for (std::size_t row = first; row < grid.horizons.size(); row += stride) {
    PredictorConfig config;
    config.horizon = grid.horizons[row];
    config.lookahead.name = "euler";
    config.lookahead.step_count = kFixedSteps;
    Predictor predictor(plant, config);
    for (const double alpha : grid.gains) {
      const lookahead::Prediction& prediction = predictor.Predict(0.0, x0, u0, true);
      Eigen::Matrix3d J;
      J.topLeftCorner<2, 2>() = A;
      J.topRightCorner<2, 1>() = B;
      J.bottomLeftCorner<1, 2>() = (-alpha / prediction.dg_du(0, 0)) * prediction.dg_dx;
      J(2, 2) = -alpha;
      const Eigen::Matrix3d M = Eigen::Matrix3d::Identity() + kMapLoopStep * J;
      if (lookahead::SpectralRadius(M) < 1.0) ++stable;
    }
  }
  return stable;
}

long MapAllThreads(const lookahead::LtiPlant& plant, const MapGrid& grid, unsigned threads) {
  std::vector<long> stable(threads, 0);
  std::vector<std::thread> workers;
  workers.reserve(threads);
  for (unsigned i = 0; i < threads; ++i) {
    workers.emplace_back([&, i] { stable[i] = MapRows(plant, grid, i, threads); });
  }
  for (std::thread& worker : workers) worker.join();
  long total = 0;
  for (const long s : stable) total += s;
  return total;
}

void RunMap(benchmark::State& state, const MapGrid& grid, unsigned threads) {
  const lookahead::LtiPlant plant = lookahead::MakePositionWithDrag(kMapDrag, kMapRampSlope);
  long stable = 0;
  for (auto _ : state) {
    stable = threads == 1 ? MapRows(plant, grid, 0, 1) : MapAllThreads(plant, grid, threads);
    benchmark::DoNotOptimize(stable);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(grid.points()));
  state.counters["stable_points"] = static_cast<double>(stable);
}

// ---------------------------------------------------------------------------------------------
// Direct CVODES: the pendulum's lookahead written against the C API, the settings of
// CvodesIntegrator (BDF, dense Newton with the analytic Jacobian, n + k forward sensitivities,
// staggered corrector, all-at-once sensitivity RHS, CVodeSensEEtolerances, CVodeSetSensErrCon
// true, max 100000 steps, stop time t1), memory reused through CVodeReInit / CVodeSensReInit.

struct RawPendulumData {
  double a = 1.0;
  double b = 0.2;
  double u = 0.0;
};

int RawRightHandSide(realtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  const auto& data = *static_cast<const RawPendulumData*>(user_data);
  const double* x = N_VGetArrayPointer(y);
  double* f = N_VGetArrayPointer(ydot);
  f[0] = x[1];
  f[1] = data.a * std::sin(x[0]) - data.b * x[1] + data.u;
  return 0;
}

int RawJacobian(realtype /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix jacobian, void* user_data,
                N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  const auto& data = *static_cast<const RawPendulumData*>(user_data);
  const double* x = N_VGetArrayPointer(y);
  double* j = SUNDenseMatrix_Data(jacobian);  // column-major 2 x 2
  j[0] = 0.0;
  j[1] = data.a * std::cos(x[0]);
  j[2] = 1.0;
  j[3] = -data.b;
  return 0;
}

// The one sensitivity the controller needs, s = dx/du: s' = J s + B, B = [0; 1].
int RawSensitivityRightHandSide(int /*count*/, realtype /*t*/, N_Vector y, N_Vector /*ydot*/,
                                N_Vector* yS, N_Vector* ySdot, void* user_data,
                                N_Vector /*tmp1*/, N_Vector /*tmp2*/) {
  const auto& data = *static_cast<const RawPendulumData*>(user_data);
  const double* x = N_VGetArrayPointer(y);
  const double* s = N_VGetArrayPointer(yS[0]);
  double* d = N_VGetArrayPointer(ySdot[0]);
  d[0] = s[1];
  d[1] = data.a * std::cos(x[0]) * s[0] - data.b * s[1] + 1.0;
  return 0;
}

void RawCheck(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("raw CVODES: ") + call + " failed");
}

class RawCvodesPendulum {
 public:
  RawCvodesPendulum(double rtol, double atol) {
    RawCheck(SUNContext_Create(nullptr, &context_), "SUNContext_Create");
    y_ = N_VNew_Serial(2, context_);
    sensitivities_ = N_VCloneVectorArray(kSensitivities, y_);
    N_VConst(0.0, y_);
    SetInitialSensitivities();
    memory_ = CVodeCreate(CV_BDF, context_);
    if (y_ == nullptr || sensitivities_ == nullptr || memory_ == nullptr) {
      throw std::runtime_error("raw CVODES: allocation failed");
    }
    RawCheck(CVodeInit(memory_, RawRightHandSide, 0.0, y_), "CVodeInit");
    RawCheck(CVodeSetUserData(memory_, &data_), "CVodeSetUserData");
    RawCheck(CVodeSStolerances(memory_, rtol, atol), "CVodeSStolerances");
    RawCheck(CVodeSetMaxNumSteps(memory_, 100000), "CVodeSetMaxNumSteps");
    matrix_ = SUNDenseMatrix(2, 2, context_);
    solver_ = SUNLinSol_Dense(y_, matrix_, context_);
    RawCheck(CVodeSetLinearSolver(memory_, solver_, matrix_), "CVodeSetLinearSolver");
    RawCheck(CVodeSetJacFn(memory_, RawJacobian), "CVodeSetJacFn");
    RawCheck(CVodeSensInit(memory_, kSensitivities, CV_STAGGERED, RawSensitivityRightHandSide,
                           sensitivities_),
             "CVodeSensInit");
    RawCheck(CVodeSensEEtolerances(memory_), "CVodeSensEEtolerances");
    RawCheck(CVodeSetSensErrCon(memory_, SUNTRUE), "CVodeSetSensErrCon");
  }
  ~RawCvodesPendulum() {
    CVodeFree(&memory_);
    SUNLinSolFree(solver_);
    SUNMatDestroy(matrix_);
    N_VDestroyVectorArray(sensitivities_, kSensitivities);
    N_VDestroy(y_);
    SUNContext_Free(&context_);
  }
  RawCvodesPendulum(const RawCvodesPendulum&) = delete;
  RawCvodesPendulum& operator=(const RawCvodesPendulum&) = delete;

  // g = x1(t0 + T) and dg/du from (x1, x2) at t0 with u held; steps receives CVODES's count.
  void Evaluate(double t0, double horizon, double x1, double x2, double u, double& g,
                double& dg_du, long& steps) {
    data_.u = u;
    double* y = N_VGetArrayPointer(y_);
    y[0] = x1;
    y[1] = x2;
    RawCheck(CVodeReInit(memory_, t0, y_), "CVodeReInit");
    SetInitialSensitivities();
    RawCheck(CVodeSensReInit(memory_, CV_STAGGERED, sensitivities_), "CVodeSensReInit");
    const double t1 = t0 + horizon;
    RawCheck(CVodeSetStopTime(memory_, t1), "CVodeSetStopTime");
    realtype reached = t0;
    RawCheck(CVode(memory_, t1, y_, &reached, CV_NORMAL), "CVode");
    RawCheck(CVodeGetSens(memory_, &reached, sensitivities_), "CVodeGetSens");
    g = y[0];
    dg_du = N_VGetArrayPointer(sensitivities_[0])[0];
    RawCheck(CVodeGetNumSteps(memory_, &steps), "CVodeGetNumSteps");
  }

 private:
  void SetInitialSensitivities() { N_VConst(0.0, sensitivities_[0]); }  // dx(t0)/du = 0

  static constexpr int kSensitivities = 1;  // dx/du only, as the toolkit's Predict(.., false)

  RawPendulumData data_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector* sensitivities_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  void* memory_ = nullptr;
};

std::string ToleranceLabel(double rtol) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0e", rtol);
  return buffer;
}

void RunToolkitCvodes(benchmark::State& state, double rtol) {
  const lookahead::InvertedPendulumPlant plant(1.0, 0.2);
  Predictor predictor(plant, LookaheadConfig("cvodes-bdf", "integrator", rtol, rtol / 100.0));
  const Vector x = BenchmarkState(2);
  const Vector u = BenchmarkInput(1);
  predictor.Predict(0.0, x, u, false);
  predictor.ResetLookaheadStatistics();
  for (auto _ : state) {
    const lookahead::Prediction& prediction = predictor.Predict(0.0, x, u, false);
    benchmark::DoNotOptimize(prediction.dg_du.data());
  }
  state.counters["internal_steps"] = static_cast<double>(predictor.lookahead_statistics().steps) /
                                     static_cast<double>(state.iterations());
}

void RunRawCvodes(benchmark::State& state, double rtol) {
  RawCvodesPendulum raw(rtol, rtol / 100.0);
  const Vector x = BenchmarkState(2);
  const Vector u = BenchmarkInput(1);
  double g = 0.0, dg_du = 0.0;
  long steps = 0;
  for (auto _ : state) {
    raw.Evaluate(0.0, kLookaheadHorizon, x(0), x(1), u(0), g, dg_du, steps);
    benchmark::DoNotOptimize(g);
    benchmark::DoNotOptimize(dg_du);
  }
  state.counters["internal_steps"] = static_cast<double>(steps);
}

// |toolkit - raw| of g and dg/du, and both step counts, at one tolerance.
nlohmann::json CompareCvodes(double rtol) {
  const lookahead::InvertedPendulumPlant plant(1.0, 0.2);
  Predictor predictor(plant, LookaheadConfig("cvodes-bdf", "integrator", rtol, rtol / 100.0));
  const Vector x = BenchmarkState(2);
  const Vector u = BenchmarkInput(1);
  const lookahead::Prediction& prediction = predictor.Predict(0.0, x, u, false);
  RawCvodesPendulum raw(rtol, rtol / 100.0);
  double g = 0.0, dg_du = 0.0;
  long steps = 0;
  raw.Evaluate(0.0, kLookaheadHorizon, x(0), x(1), u(0), g, dg_du, steps);
  return {{"rtol", rtol},
          {"abs_difference_g", std::abs(prediction.g(0) - g)},
          {"abs_difference_dg_du", std::abs(prediction.dg_du(0, 0) - dg_du)},
          {"toolkit_internal_steps", predictor.lookahead_statistics().steps},
          {"raw_internal_steps", steps}};
}

// ---------------------------------------------------------------------------------------------
// Registration, run and report.

struct Settings {
  int repetitions = 7;
  double min_time = 0.2;
};

void Register(const std::string& name, const Settings& settings,
              std::function<void(benchmark::State&)> body, bool real_time = false) {
  auto* benchmark = benchmark::RegisterBenchmark(
      name.c_str(), [body = std::move(body)](benchmark::State& state) { body(state); });
  benchmark->Repetitions(settings.repetitions)->MinTime(settings.min_time);
  if (real_time) benchmark->UseRealTime();
}

std::string FormatTime(double nanoseconds) {
  char buffer[64];
  if (!std::isfinite(nanoseconds)) return "n/a";
  if (nanoseconds < 1e3) {
    std::snprintf(buffer, sizeof buffer, "%.0f ns", nanoseconds);
  } else if (nanoseconds < 1e6) {
    std::snprintf(buffer, sizeof buffer, "%.2f us", nanoseconds / 1e3);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.2f ms", nanoseconds / 1e6);
  }
  return buffer;
}

std::string FormatNumber(double value, const char* format = "%.3g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// The measured repetitions by benchmark name, and the statistics the summary quotes.
struct Results {
  const std::map<std::string, Measurement>& measured;

  double median(const std::string& name) const {
    const auto it = measured.find(name);
    if (it == measured.end()) throw std::runtime_error("benchmark " + name + " did not run");
    return Median(it->second.nanoseconds);
  }
  // The fastest repetition: on a machine whose load comes in bursts (a shared VM) it is the
  // steadier estimate of the undisturbed time; the targets are judged on the medians.
  double minimum(const std::string& name) const {
    const std::vector<double>& values = measured.at(name).nanoseconds;
    return *std::min_element(values.begin(), values.end());
  }
  double wall_median(const std::string& name) const {
    return Median(measured.at(name).wall_nanoseconds);
  }
  double counter(const std::string& name, const std::string& key) const {
    const auto& counters = measured.at(name).counters;
    const auto it = counters.find(key);
    return it == counters.end() ? std::nan("") : it->second;
  }
};

// Checks before timing: equal work in toolkit and baseline, toolkit and raw CVODES.
struct Checks {
  TrajectoryCheck euler;
  TrajectoryCheck rk4;
  nlohmann::json cvodes = nlohmann::json::array();
};

Checks RunChecks() {
  Checks checks;
  checks.euler = CompareTrajectories("euler");
  checks.rk4 = CompareTrajectories("rk4");
  for (const double rtol : kCvodesTolerances) checks.cvodes.push_back(CompareCvodes(rtol));
  return checks;
}

// Every lookahead benchmark: plant x integrator x derivative method, and the LTI closed form.
std::vector<LookaheadBenchmark> LookaheadBenchmarks() {
  std::vector<LookaheadBenchmark> lookaheads;
  for (const std::string plant : {"pendulum", "lti4"}) {
    for (const std::string& integrator : lookahead::IntegratorNames()) {
      for (const std::string method : {"integrator", "finite-difference"}) {
        lookaheads.push_back({plant, integrator, method});
      }
    }
  }
  lookaheads.push_back({"lti4", "none", "analytic"});
#if LOOKAHEAD_HAVE_EXPRESSIONS
  for (const std::string integrator : {"euler", "rk4"}) {
    lookaheads.push_back({"pendulum-expression", integrator, "integrator"});
    lookaheads.push_back({"pendulum-compiled", integrator, "integrator"});
  }
  lookaheads.push_back({"pendulum-muparser", "euler", "integrator"});
#endif
  return lookaheads;
}

#if LOOKAHEAD_HAVE_EXPRESSIONS
// The generated-controller cases (performance_controller_step.h), prepared before the
// benchmarks run.
using ControllerStepCases = std::vector<std::unique_ptr<lookahead::performance::ControllerStepCase>>;

ControllerStepCases PrepareControllerSteps(bool quick) {
  ControllerStepCases cases;
  cases.push_back(lookahead::performance::PrepareControllerStepCase(
      "pendulum-sine", lookahead::performance::PendulumSineSampledCase(quick ? 5.0 : 35.0)));
  cases.push_back(lookahead::performance::PrepareControllerStepCase(
      "quadrotor-figure-eight", lookahead::performance::QuadrotorFigureEightCase()));
  return cases;
}

// controller_step/<case>/library and .../generated: one step each, cycling over the samples.
void RegisterControllerSteps(ControllerStepCases& cases, const Settings& settings) {
  for (auto& c : cases) {
    lookahead::performance::ControllerStepCase* step_case = c.get();
    Register("controller_step/" + c->name + "/library", settings,
             [step_case](benchmark::State& state) {
               Vector rate(step_case->inputs[0].size());
               for (auto _ : state) {
                 lookahead::performance::LibraryStep(*step_case, rate);
                 benchmark::DoNotOptimize(rate.data());
               }
             });
    Register("controller_step/" + c->name + "/generated", settings,
             [step_case](benchmark::State& state) {
               std::vector<double> u(static_cast<std::size_t>(step_case->inputs[0].size()));
               for (auto _ : state) {
                 benchmark::DoNotOptimize(lookahead::performance::GeneratedStep(*step_case, u.data()));
               }
             });
  }
}
#endif

void RegisterBenchmarks(const std::vector<LookaheadBenchmark>& lookaheads, const MapGrid& grid,
                        unsigned threads, const Settings& settings) {
  for (const LookaheadBenchmark& spec : lookaheads) {
    Register(spec.Name(), settings, [spec](benchmark::State& state) { RunLookahead(state, spec); });
  }
  for (const std::string lookahead_name : {"euler", "rk4"}) {
    Register("case/toolkit-simulate/" + lookahead_name, settings,
             [lookahead_name](benchmark::State& state) { RunToolkitCase(state, lookahead_name); });
    Register("case/fused/" + lookahead_name, settings,
             [lookahead_name](benchmark::State& state) { RunFusedCase(state, lookahead_name); });
  }
  Register("case/toolkit-closed-loop-system/euler", settings, RunClosedLoopSystemCase);
  Register("map/1-thread", settings,
           [&grid](benchmark::State& state) { RunMap(state, grid, 1); }, true);
  Register("map/all-threads", settings,
           [&grid, threads](benchmark::State& state) { RunMap(state, grid, threads); }, true);
  for (const double rtol : kCvodesTolerances) {
    Register("cvodes/toolkit/" + ToleranceLabel(rtol), settings,
             [rtol](benchmark::State& state) { RunToolkitCvodes(state, rtol); });
    Register("cvodes/raw/" + ToleranceLabel(rtol), settings,
             [rtol](benchmark::State& state) { RunRawCvodes(state, rtol); });
  }
}

// Runs the registered benchmarks, repetitions randomly interleaved, into the reporter.
void RunBenchmarks(CollectingReporter& reporter) {
  std::vector<std::string> arguments{kStudy, "--benchmark_enable_random_interleaving=true"};
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (!reporter.errors().empty()) throw std::runtime_error(reporter.errors().front());
}

// The machine, the settings and one case per benchmark.
void AddRunDescription(const Results& results, const Settings& settings,
                       const lookahead::StudyOptions& options, unsigned threads,
                       const std::string& load_start, const std::string& load_end,
                       lookahead::JsonSummary& summary) {
  nlohmann::json& root = summary.root();
  root["machine"] = {{"cpu_model", CpuModel()},
                     {"nproc", threads},
                     {"compiler", __VERSION__},
                     {"loadavg_start", load_start},
                     {"loadavg_end", load_end}};
  root["settings"] = {
      {"repetitions", settings.repetitions},
      {"min_time_seconds", settings.min_time},
      {"random_interleaving", true},
      {"quick", options.quick},
      {"statistic",
       "median over repetitions of the mean CPU time per iteration (median_ns; the machine is "
       "shared, and CPU time does not count the time the process waits for a core); the "
       "wall-clock median is beside it (median_wall_ns); the all-threads map uses wall time"},
      {"options", options.ToJson()}};
  for (const auto& [name, m] : results.measured) {
    nlohmann::json metrics = {{"median_ns", Median(m.nanoseconds)},
                              {"median_wall_ns", Median(m.wall_nanoseconds)},
                              {"min_ns", *std::min_element(m.nanoseconds.begin(),
                                                           m.nanoseconds.end())},
                              {"max_ns", *std::max_element(m.nanoseconds.begin(),
                                                           m.nanoseconds.end())},
                              {"repetitions", m.nanoseconds.size()},
                              {"iterations_last_repetition", m.iterations}};
    for (const auto& [key, value] : m.counters) metrics[key] = value;
    summary.AddCase({{"label", name}, {"params", {{"benchmark", name}}}, {"metrics", metrics}});
  }
}

// lookahead_timings (summary and CSV).
void AddLookaheadTimings(const Results& results, const std::vector<LookaheadBenchmark>& lookaheads,
                         nlohmann::json& root, const std::filesystem::path& csv_path) {
  nlohmann::json timings = nlohmann::json::array();
  lookahead::CsvTable csv({"plant", "T", "integrator", "derivative_method", "median_ns",
                           "internal_steps", "rhs_evaluations", "integrator_calls"});
  for (const LookaheadBenchmark& spec : lookaheads) {
    const std::string name = spec.Name();
    timings.push_back({{"plant", spec.plant},
                       {"T", kLookaheadHorizon},
                       {"integrator", spec.integrator},
                       {"derivative_method", spec.method},
                       {"median_ns", results.median(name)},
                       {"internal_steps", results.counter(name, "internal_steps")},
                       {"rhs_evaluations", results.counter(name, "rhs_evaluations")},
                       {"integrator_calls", results.counter(name, "integrator_calls")}});
    csv.AddMixedRow({spec.plant, kLookaheadHorizon, spec.integrator, spec.method,
                     results.median(name), results.counter(name, "internal_steps"),
                     results.counter(name, "rhs_evaluations"),
                     results.counter(name, "integrator_calls")});
  }
  root["lookahead_timings"] = timings;
  csv.WriteCsv(csv_path);
}

// The whole pendulum_sine case against the hand-fused baseline.
struct WholeCase {
  double toolkit_euler, fused_euler, toolkit_rk4, fused_rk4, closed_loop_system;
  double ratio_to_fused, ratio_to_fused_rk4, minimum_ratio_to_fused, minimum_ratio_to_fused_rk4;
};

WholeCase AddWholeCase(const Results& results, nlohmann::json& root) {
  WholeCase w;
  w.toolkit_euler = results.median("case/toolkit-simulate/euler");
  w.fused_euler = results.median("case/fused/euler");
  w.toolkit_rk4 = results.median("case/toolkit-simulate/rk4");
  w.fused_rk4 = results.median("case/fused/rk4");
  w.closed_loop_system = results.median("case/toolkit-closed-loop-system/euler");
  w.ratio_to_fused = w.toolkit_euler / w.fused_euler;
  w.ratio_to_fused_rk4 = w.toolkit_rk4 / w.fused_rk4;
  root["ratio_to_fused"] = w.ratio_to_fused;
  root["ratio_to_fused_rk4"] = w.ratio_to_fused_rk4;
  root["ratio_to_fused_closed_loop_system"] = w.closed_loop_system / w.fused_euler;
  w.minimum_ratio_to_fused =
      results.minimum("case/toolkit-simulate/euler") / results.minimum("case/fused/euler");
  w.minimum_ratio_to_fused_rk4 =
      results.minimum("case/toolkit-simulate/rk4") / results.minimum("case/fused/rk4");
  root["whole_case"] = {
      {"case", "pendulum_sine T = 0.15, alpha = 20, Euler loop dt = 0.01 to 35 s, lookahead "
               "100 steps with the exact discrete sensitivity"},
      {"toolkit_simulate_euler_ns", w.toolkit_euler},
      {"fused_euler_ns", w.fused_euler},
      {"toolkit_simulate_rk4_ns", w.toolkit_rk4},
      {"fused_rk4_ns", w.fused_rk4},
      {"toolkit_closed_loop_system_euler_ns", w.closed_loop_system},
      {"included",
       "toolkit: building plant, reference, Predictor, NewtonFlowController and running "
       "Simulate with output_step = t_final (2 recorded samples, each with one extra lookahead: "
       "3502 lookaheads against the baseline's 3500); closed-loop-system: the same objects, "
       "ClosedLoopSystem and one EulerIntegrator::Advance over [0, 35] (3500 lookaheads); "
       "fused: one function on doubles, 3500 loop steps, no recording"}};
  return w;
}

// The stability-map kernel. One thread: CPU time (what one core delivers); all threads: wall
// time (CPU time would count the main thread only).
struct MapRates {
  double one, all, points;
};

MapRates AddMap(const Results& results, const MapGrid& grid, unsigned threads,
                nlohmann::json& root) {
  const double map_one = results.median("map/1-thread");
  const double map_one_wall = results.wall_median("map/1-thread");
  const double map_all = results.wall_median("map/all-threads");
  const auto points = static_cast<double>(grid.points());
  root["map_points_per_second"] = {
      {"one_thread", points / (map_one * 1e-9)},
      {"one_thread_wall_clock", points / (map_one_wall * 1e-9)},
      {"all_threads", points / (map_all * 1e-9)},
      {"threads", threads},
      {"grid_points", grid.points()},
      {"stable_points_one_thread", results.counter("map/1-thread", "stable_points")},
      {"stable_points_all_threads", results.counter("map/all-threads", "stable_points")},
      {"kernel",
       "position example (Eq. 26, a = -1): per (T, alpha) point one Predictor::Predict of "
       "dg/du and dg/dx (Euler lookahead, 100 steps) and the eigenvalues of I + dt J (dt = "
       "0.01); one Predictor built per T row. This is the kernel of the stability map, not the "
       "stability_boundary study itself."}};
  return {map_one, map_all, points};
}

// The toolkit's cvodes-bdf lookahead against raw CVODES; returns the worst median ratio and
// fills the fastest-repetition ratios.
double AddCvodes(const Results& results, nlohmann::json& root,
                 nlohmann::json& minimum_ratio_to_raw) {
  nlohmann::json cvodes_rows = nlohmann::json::array();
  nlohmann::json ratio_to_raw = nlohmann::json::object();
  minimum_ratio_to_raw = nlohmann::json::object();
  double worst_raw_ratio = 0.0;
  for (const double rtol : kCvodesTolerances) {
    const std::string label = ToleranceLabel(rtol);
    const double toolkit = results.median("cvodes/toolkit/" + label);
    const double raw = results.median("cvodes/raw/" + label);
    ratio_to_raw[label] = toolkit / raw;
    minimum_ratio_to_raw[label] =
        results.minimum("cvodes/toolkit/" + label) / results.minimum("cvodes/raw/" + label);
    worst_raw_ratio = std::max(worst_raw_ratio, toolkit / raw);
    cvodes_rows.push_back({{"rtol", rtol},
                           {"atol", rtol / 100.0},
                           {"toolkit_ns", toolkit},
                           {"raw_ns", raw},
                           {"ratio_to_raw_cvodes", toolkit / raw},
                           {"toolkit_internal_steps",
                            results.counter("cvodes/toolkit/" + label, "internal_steps")},
                           {"raw_internal_steps",
                            results.counter("cvodes/raw/" + label, "internal_steps")}});
  }
  root["ratio_to_raw_cvodes"] = ratio_to_raw;
  root["cvodes"] = cvodes_rows;
  return worst_raw_ratio;
}

// The expression pendulum's lookahead against the compiled pendulum's (same settings); NaN
// when lookahead::expression is not built.
struct ExpressionRatio {
  double euler = std::nan("");  // the evaluator compiled
  double rk4 = std::nan("");
  double tape_euler = std::nan("");  // the tape
  double tape_rk4 = std::nan("");
};

ExpressionRatio AddExpressionRatio(const Results& results, nlohmann::json& root) {
  ExpressionRatio ratio;
#if LOOKAHEAD_HAVE_EXPRESSIONS
  const auto name = [](const std::string& plant, const std::string& integrator) {
    return LookaheadBenchmark{plant, integrator, "integrator"}.Name();
  };
  const auto ratio_of = [&](const std::string& plant, const std::string& integrator) {
    return results.median(name(plant, integrator)) / results.median(name("pendulum", integrator));
  };
  ratio.euler = ratio_of("pendulum-compiled", "euler");
  ratio.rk4 = ratio_of("pendulum-compiled", "rk4");
  ratio.tape_euler = ratio_of("pendulum-expression", "euler");
  ratio.tape_rk4 = ratio_of("pendulum-expression", "rk4");
  root["ratio_expression_to_compiled"] = ratio.euler;
  root["expression_plant"] = {
      {"ratio_expression_to_compiled_euler", ratio.euler},
      {"ratio_expression_to_compiled_rk4", ratio.rk4},
      {"ratio_tape_to_compiled_euler", ratio.tape_euler},
      {"ratio_tape_to_compiled_rk4", ratio.tape_rk4},
      {"ratio_muparser_to_compiled_euler",
       results.median(name("pendulum-muparser", "euler")) /
           results.median(name("pendulum", "euler"))},
      {"ratio_expression_to_compiled_fastest_repetitions",
       results.minimum(name("pendulum-compiled", "euler")) /
           results.minimum(name("pendulum", "euler"))},
      {"ratio_tape_to_compiled_fastest_repetitions",
       results.minimum(name("pendulum-expression", "euler")) /
           results.minimum(name("pendulum", "euler"))},
      {"case",
       "one Predict (g and dg/du) of the pendulum, T = 0.15, 100 steps: the plant written as "
       "expressions (GiNaC Jacobians; evaluated by the evaluator compiled, the tape's C "
       "compiled at load, for ratio_expression_to_compiled; by the tape for the tape ratios; "
       "by muParser's bytecode for the muparser ratio) against InvertedPendulumPlant"}};
#else
  root["ratio_expression_to_compiled"] = nullptr;
  root["expression_plant"] = {{"note", "lookahead::expression was not built"}};
#endif
  return ratio;
}

#if LOOKAHEAD_HAVE_EXPRESSIONS
constexpr double kTargetRatioGeneratedToLibrary = 1.1;
constexpr double kTargetLatencyP99Microseconds = 25.0;

// The generated controllers' rows: step ratios, input agreement, the quadrotor's latency beside
// the published figures. Returns the worst ratio.
double AddGeneratedController(const Results& results, const ControllerStepCases& cases,
                              const lookahead::performance::StepLatency& latency,
                              nlohmann::json& root, std::ostringstream& table) {
  nlohmann::json rows = nlohmann::json::object();
  double worst = 0.0;
  table << "\nGenerated controller (codegen, compiled by the system C compiler, loaded with "
           "dlopen) against the library's sampled-data step (InputRate) at the same samples of "
           "the case's run:\n\n| case | library step | generated step | ratio (target <= 1.1) "
           "| max input difference (relative) |\n|---|---|---|---|---|\n";
  for (const auto& c : cases) {
    const double library = results.median("controller_step/" + c->name + "/library");
    const double generated = results.median("controller_step/" + c->name + "/generated");
    const double ratio = generated / library;
    worst = std::max(worst, ratio);
    rows[c->name] = {{"library_step_ns", library},
                     {"generated_step_ns", generated},
                     {"ratio_generated_to_library", ratio},
                     {"max_relative_input_difference", c->max_relative_input_difference},
                     {"samples", c->times.size()}};
    table << "| " << c->name << " | " << FormatTime(library) << " | " << FormatTime(generated)
          << " | " << FormatNumber(ratio) << " | "
          << FormatNumber(c->max_relative_input_difference) << " |\n";
  }
  root["generated_controller"] = {
      {"cases", rows},
      {"ratio_generated_to_library_max", worst},
      {"quadrotor_step_latency_us",
       {{"steps", latency.steps},
        {"median", latency.median_us},
        {"p99", latency.p99_us},
        {"max", latency.max_us},
        {"published",
         {{"nr_quadrotor_x86_ms", {0.5, 0.9}},
          {"nr_quadrotor_raspberry_pi4_ms", {2.0, 4.0}},
          {"acados_nmpc_ms", {2.2, 2.4}},
          {"note", "published figures of other implementations and machines, not measured here"}}}}},
      {"note",
       "ratio = median generated step / median library step (InputRate), both cycling over the "
       "samples of the case's own sampled-data run; latency: single generated steps of the "
       "quadrotor figure-eight timed one by one with steady_clock"}};
  root["targets"]["ratio_generated_to_library_max"] = kTargetRatioGeneratedToLibrary;
  root["targets"]["ratio_generated_to_library_met"] = worst <= kTargetRatioGeneratedToLibrary;
  root["targets"]["quadrotor_step_latency_p99_us_max"] = kTargetLatencyP99Microseconds;
  root["targets"]["quadrotor_step_latency_p99_met"] =
      latency.p99_us <= kTargetLatencyP99Microseconds;
  root["checks"]["generated_controller_max_relative_input_difference"] =
      std::max(cases[0]->max_relative_input_difference, cases[1]->max_relative_input_difference);
  table << "\nGenerated quadrotor step, " << latency.steps << " steps one by one: median "
        << FormatNumber(latency.median_us) << " us, p99 " << FormatNumber(latency.p99_us)
        << " us (target <= 25 us), max " << FormatNumber(latency.max_us)
        << " us. Published (other implementations and machines, not measured here): NR "
           "quadrotor 0.5-0.9 ms per step on x86, 2-4 ms on a Raspberry Pi 4; acados NMPC "
           "2.2-2.4 ms.\n";
  return worst;
}
#endif

void AddTargetsAndChecks(const WholeCase& w, const nlohmann::json& minimum_ratio_to_raw,
                         double worst_raw_ratio, const ExpressionRatio& expression,
                         const Checks& checks, nlohmann::json& root) {
  root["ratios_of_fastest_repetitions"] = {
      {"ratio_to_fused", w.minimum_ratio_to_fused},
      {"ratio_to_fused_rk4", w.minimum_ratio_to_fused_rk4},
      {"ratio_to_raw_cvodes", minimum_ratio_to_raw},
      {"meaning",
       "the same ratios from the fastest repetition of each benchmark instead of the median: "
       "the steadier estimate when the machine's load comes in bursts; targets are judged on "
       "the medians"}};
  root["targets"] = {{"ratio_to_fused_max", kTargetRatioToFused},
                     {"ratio_to_fused_met", w.ratio_to_fused <= kTargetRatioToFused},
                     {"ratio_to_fused_rk4_met", w.ratio_to_fused_rk4 <= kTargetRatioToFused},
                     {"ratio_to_raw_cvodes_max", kTargetRatioToRawCvodes},
                     {"ratio_to_raw_cvodes_met", worst_raw_ratio <= kTargetRatioToRawCvodes},
                     {"ratio_expression_to_compiled_max", kTargetRatioExpressionToCompiled},
                     {"ratio_expression_to_compiled_met",
                      expression.euler <= kTargetRatioExpressionToCompiled}};
  root["checks"] = {
      {"trajectory_max_abs_difference_euler", checks.euler.max_abs_difference},
      {"trajectory_max_abs_difference_rk4", checks.rk4.max_abs_difference},
      {"trajectory_samples", checks.euler.samples},
      {"final_z_euler", checks.euler.final_z},
      {"final_z_rk4", checks.rk4.final_z},
      {"cvodes", checks.cvodes}};
}

// The README table: whole case, map kernel, CVODES.
void WriteCaseTable(const WholeCase& w, const MapRates& map, const Checks& checks,
                    const nlohmann::json& cvodes_rows, const nlohmann::json& minimum_ratio_to_raw,
                    unsigned threads, std::ostringstream& table) {
  table << "| benchmark | median | note |\n|---|---|---|\n";
  table << "| pendulum_sine case, toolkit (Simulate), Euler lookahead | "
        << FormatTime(w.toolkit_euler) << " | ratio_to_fused = " << FormatNumber(w.ratio_to_fused)
        << " (target <= 1.25; fastest repetitions: " << FormatNumber(w.minimum_ratio_to_fused)
        << ") |\n";
  table << "| pendulum_sine case, toolkit (ClosedLoopSystem + EulerIntegrator) | "
        << FormatTime(w.closed_loop_system)
        << " | ratio = " << FormatNumber(w.closed_loop_system / w.fused_euler) << " |\n";
  table << "| pendulum_sine case, hand-fused baseline, Euler | " << FormatTime(w.fused_euler)
        << " | max trajectory difference " << FormatNumber(checks.euler.max_abs_difference)
        << " |\n";
  table << "| pendulum_sine case, toolkit (Simulate), RK4 lookahead | "
        << FormatTime(w.toolkit_rk4) << " | ratio_to_fused_rk4 = "
        << FormatNumber(w.ratio_to_fused_rk4) << " (target <= 1.25; fastest repetitions: "
        << FormatNumber(w.minimum_ratio_to_fused_rk4) << ") |\n";
  table << "| pendulum_sine case, hand-fused baseline, RK4 | " << FormatTime(w.fused_rk4)
        << " | max trajectory difference " << FormatNumber(checks.rk4.max_abs_difference)
        << " |\n";
  table << "| stability-map kernel, 1 thread | " << FormatTime(map.one / map.points)
        << " per point | " << FormatNumber(map.points / (map.one * 1e-9), "%.0f")
        << " points/s |\n";
  table << "| stability-map kernel, " << threads << " threads | "
        << FormatTime(map.all / map.points) << " per point | "
        << FormatNumber(map.points / (map.all * 1e-9), "%.0f") << " points/s |\n";
  for (const auto& row : cvodes_rows) {
    const std::string label = ToleranceLabel(row["rtol"].get<double>());
    table << "| cvodes-bdf lookahead, rtol " << label << ", toolkit / raw CVODES | "
          << FormatTime(row["toolkit_ns"].get<double>()) << " / "
          << FormatTime(row["raw_ns"].get<double>()) << " | ratio_to_raw_cvodes = "
          << FormatNumber(row["ratio_to_raw_cvodes"].get<double>()) << " (fastest repetitions: "
          << FormatNumber(minimum_ratio_to_raw[label].get<double>()) << "), "
          << FormatNumber(row["toolkit_internal_steps"].get<double>(), "%.0f")
          << " internal steps |\n";
  }
}

// The lookahead table: integrator x (plant, derivative method).
void WriteLookaheadTable(const Results& results, std::ostringstream& table) {
  table << "\nLookahead evaluation (g and dg/du), T = 0.15, median per evaluation:\n\n";
  table << "| integrator | pendulum, integrator | pendulum, finite-difference | "
           "lti4, integrator | lti4, finite-difference |\n|---|---|---|---|---|\n";
  for (const std::string& integrator : lookahead::IntegratorNames()) {
    table << "| " << integrator;
    for (const std::string plant : {"pendulum", "lti4"}) {
      for (const std::string method : {"integrator", "finite-difference"}) {
        table << " | "
              << FormatTime(results.median(LookaheadBenchmark{plant, integrator, method}.Name()));
      }
    }
    table << " |\n";
  }
  table << "| analytic (LTI closed form) | | | "
        << FormatTime(results.median(LookaheadBenchmark{"lti4", "none", "analytic"}.Name()))
        << " | |\n";
}

int RunPerformance(const lookahead::StudyOptions& options, const Settings& requested) {
  Settings settings = requested;
  if (options.quick) {
    settings.repetitions = std::min(settings.repetitions, 2);
    settings.min_time = std::min(settings.min_time, 0.01);
  }
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  const std::string load_start = LoadAverage();
  const Checks checks = RunChecks();

  const std::vector<LookaheadBenchmark> lookaheads = LookaheadBenchmarks();
  const MapGrid grid = MakeMapGrid(options.quick);
  RegisterBenchmarks(lookaheads, grid, threads, settings);
#if LOOKAHEAD_HAVE_EXPRESSIONS
  ControllerStepCases controller_steps = PrepareControllerSteps(options.quick);
  RegisterControllerSteps(controller_steps, settings);
#endif
  CollectingReporter reporter;
  RunBenchmarks(reporter);
#if LOOKAHEAD_HAVE_EXPRESSIONS
  const lookahead::performance::StepLatency latency =
      lookahead::performance::MeasureGeneratedLatency(*controller_steps[1],
                                                      options.quick ? 10000 : 100000);
#endif
  const std::string load_end = LoadAverage();
  const Results results{reporter.measurements()};

  lookahead::JsonSummary summary(kStudy, options.command_line);
  nlohmann::json& root = summary.root();
  AddRunDescription(results, settings, options, threads, load_start, load_end, summary);
  AddLookaheadTimings(results, lookaheads, root, options.out / "lookahead_timings.csv");
  const WholeCase whole = AddWholeCase(results, root);
  const MapRates map = AddMap(results, grid, threads, root);
  nlohmann::json minimum_ratio_to_raw;
  const double worst_raw_ratio = AddCvodes(results, root, minimum_ratio_to_raw);
  const ExpressionRatio expression = AddExpressionRatio(results, root);
  AddTargetsAndChecks(whole, minimum_ratio_to_raw, worst_raw_ratio, expression, checks, root);
#if LOOKAHEAD_HAVE_EXPRESSIONS
  std::ostringstream generated_table;
  AddGeneratedController(results, controller_steps, latency, root, generated_table);
#endif
  summary.Write(options.out / "summary.json");

  // The table (stdout and table.md).
  std::ostringstream table;
  table << "Machine: " << CpuModel() << ", " << threads << " threads; load average "
        << load_start << " (start), " << load_end << " (end). Medians of "
        << settings.repetitions << " repetitions of the CPU time per iteration (the all-threads "
           "map: wall time).\n\n";
  WriteCaseTable(whole, map, checks, root["cvodes"], minimum_ratio_to_raw, threads, table);
  WriteLookaheadTable(results, table);
  if (std::isfinite(expression.euler)) {
    table << "\nThe pendulum as an expression plant (lookahead::expression), g and dg/du, "
             "T = 0.15, 100 steps, evaluator compiled: Euler "
          << FormatTime(results.median("lookahead/pendulum-compiled/euler/integrator"))
          << " (ratio_expression_to_compiled = " << FormatNumber(expression.euler)
          << ", target <= 1.2), RK4 "
          << FormatTime(results.median("lookahead/pendulum-compiled/rk4/integrator"))
          << " (ratio " << FormatNumber(expression.rk4) << "); evaluated by the tape, Euler "
          << FormatTime(results.median("lookahead/pendulum-expression/euler/integrator"))
          << " (ratio " << FormatNumber(expression.tape_euler) << "), RK4 "
          << FormatTime(results.median("lookahead/pendulum-expression/rk4/integrator"))
          << " (ratio " << FormatNumber(expression.tape_rk4) << "); by muParser, "
          << "Euler " << FormatTime(results.median("lookahead/pendulum-muparser/euler/integrator"))
          << ".\n";
  }
#if LOOKAHEAD_HAVE_EXPRESSIONS
  table << generated_table.str();
#endif
  std::cout << table.str();
  lookahead::WriteFileAtomically(options.out / "table.md", table.str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Settings settings;
  lookahead::StudyDescription description;
  description.name = kStudy;
  description.summary =
      "Timing of the toolkit: lookahead evaluations for every integrator and "
      "derivative method, the whole pendulum_sine case against a hand-fused baseline, the "
      "stability-map kernel and CVODES against a direct CVODES call. Writes summary.json, "
      "lookahead_timings.csv and table.md.";
  description.add_flags = [&settings](CLI::App& app) {
    app.add_option("--repetitions", settings.repetitions,
                   "repetitions of each benchmark (the median is quoted)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--min-time", settings.min_time,
                   "minimum seconds per repetition of each benchmark")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
  };
  // The benchmarks time fixed, named settings (the cases of the performance targets); a
  // settings flag would silently not apply, so every one is refused as a usage error.
  description.setting_groups = {};
  description.settings_refused_why =
      "the performance study times fixed cases; of the shared flags it takes only --out and "
      "--quick (see --help for --repetitions and --min-time)";
  return lookahead::RunStudy(argc, argv, description,
                             [&settings](const lookahead::StudyOptions& options) {
                               return RunPerformance(options, settings);
                             });
}
