// NR against NMPC: the Newton-Raphson flow controller and the tracking NMPC baseline
// (lookahead::nmpc over IPOPT) in one process, on the same plant, the same lookahead
// integrator and the same sampled-data loop, measured the same way (this thread's CPU time of
// each control step).
//
// Cases: the pendulum-sine case of paper Fig. 5 (a = 1, b = 0.2, r = pi/6 + (pi/8) sin t,
// t to 35 s, E = int_5^35 |r - x1| dt), controller sampled at 100 Hz (h = 0.01, the paper's
// Euler loop step; the plant advanced by one Euler step per sample, which is the paper's loop).
// NR: T = 0.15, alpha = 20, the paper's Euler lookahead of 100 steps (step 0.0015): the paper
// law and the feed-forward law, each without and with the box |u| <= 2 kept by the integral
// control barrier function (gamma = 20). NMPC: Q = 100, R = 1e-4 (on u_i - u_{i-1}),
// terminal weight 1, Gauss-Newton Hessian, each interval h integrated by Euler steps of
// 0.0015 (7 steps, the NR lookahead's step), the same box where set; horizons N = 10, 20, 40
// at tolerance 1e-6, N = 20 at 1e-3 and without the box, and the RTI-like max_iterations = 1,
// 2, 3 warm-started (the iterate applied). Per controller: E, the tracking RMSE over the same
// window (TrackingRmse: of the position for the quadrotor), mean |e|, peak |u|, box violation,
// CPU per control step (median, p95, p99, max us), IPOPT iterations, failures. Second case
// (full run only): the two tanks of data/cases/two_tanks.toml, a plant the
// toolkit does not ship (x1' = u - c1 sqrt(x1), x2' = c1 sqrt(x1) - c2 sqrt(x2), y = x2,
// c1 = 0.5, c2 = 0.4, written here as a Plant with exact Jacobians), level 1 from half-full
// tanks, 40 s, E over [0, 40], sampled at 10 Hz (h = 0.1, Euler loop steps of 0.01); NR T = 1.5,
// alpha = 1, RK4 lookahead steps of 0.03 (the case's 50), box 0.1 <= u <= 0.6; NMPC Q = 100,
// R = 0.01, the same RK4 steps (4 per interval), N = 10, 20, RTI-like with one iteration, the
// same box, and N = 20 without it. Third and fourth cases: the quadrotor (QuadrotorPathCase,
// 1 kg) on the horizontal circle (full run) and the figure-eight of `variants` at 2 m/s, 5 s
// (variants flies 10 s), RMSE and E over [1, 5]; 100 Hz, RK4 plant steps; NR T = 0.5,
// alpha = 10, RK4 lookahead steps of T / 20 = 0.025, box on the thrust only, 7.5 <= F <= 10.2 N
// (barrier gamma = 20); NMPC Q = (100, 100, 100, 10) on (x, y, z, yaw), R = 1e-3 on the
// changes of thrust and rates, one RK4 step of 0.01 per interval (the NR's step, rounded to
// the interval), N = 20 and RTI-like with one iteration, both with the thrust box.
// The published acados and NR figures of the follow-up papers are listed beside
// ours, labelled as published (they come from other plants and machines).
// Run:    nmpc_comparison [--out DIR] [--quick]  (quick: the pendulum to 3 s, NR paper law and
//         NMPC N = 10 without the box, converged and RTI-like with one iteration; the
//         quadrotor figure-eight to 1 s, NR paper law and NMPC N = 10 converged)
// Writes: DIR/summary.json, DIR/<controller>.csv, DIR/nmpc_comparison_error_compute.{png,svg}
//         (E and RMSE against median CPU per step, one point per controller and setting, a
//         column per case), DIR/nmpc_comparison_trajectories.{png,svg} (pendulum x1 against
//         r, and u), DIR/nmpc_comparison_two_tanks.{png,svg} (level and pump, full run),
//         DIR/nmpc_comparison_quadrotor.{png,svg} (top views, the figure-eight's thrust
//         against its box); a table on stdout.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "common/closed_loop_case.h"
#include "common/closed_loop_study.h"
#include "common/study_options.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/input_limits.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/validation.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/io/padded_axis_range.h"
#include "lookahead/nmpc/nmpc_case.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/simulation/quadrotor_path_case.h"
#include "lookahead/simulation/step_compute_statistics.h"
#include "lookahead/simulation/tracking_rmse.h"
#include "lookahead/systems/inverted_pendulum_plant.h"

namespace {

using namespace lookahead;

constexpr double kFullRun = 35.0;     // s, the paper's
constexpr double kQuickRun = 3.0;     // s
constexpr double kWindowStart = 5.0;  // s, the paper's E starts at t = 5
constexpr double kQuickWindowStart = 1.0;
constexpr double kSamplePeriod = 0.01;  // s: 100 Hz, the paper's loop step
constexpr double kHorizonT = 0.15;      // the NR lookahead horizon of Fig. 5
constexpr double kAlpha = 20.0;
constexpr double kLookaheadStep = kHorizonT / 100.0;  // the paper's 100 Euler steps
constexpr double kInputBound = 2.0;     // |u| <= 2, as the variants study
constexpr double kBarrierGamma = 20.0;  // gamma dt = 0.2 <= 1

// The two tanks (full run).
constexpr double kTanksRun = 40.0;            // s
constexpr double kTanksSamplePeriod = 0.1;    // s: 10 Hz
constexpr double kTanksLoopStep = 0.01;       // s, the case file's Euler loop step
constexpr double kTanksT = 1.5;
constexpr double kTanksLookaheadStep = kTanksT / 50.0;  // the case file's 50 RK4 steps
constexpr double kTanksPumpMin = 0.1;
constexpr double kTanksPumpMax = 0.6;

// The quadrotor circle and figure-eight of `variants` (full run; quick: the figure-eight,
// shorter), its thrust box; the NR's RK4 lookahead steps T / 20 also integrate the NMPC's
// intervals (one step per 0.01 s sample).
constexpr double kQuadRun = 5.0;         // s (variants flies 10 s)
constexpr double kQuadQuickRun = 1.0;    // s
constexpr double kQuadWindowStart = 1.0; // s
constexpr double kQuadSpeed = 2.0;       // m/s, the variants' fast paths
constexpr double kThrustMin = 7.5;       // N (1 kg: hover 9.81 N), the variants' thrust box
// N. The free laws peak at 10.3 (circle) and 10.6 N (figure-eight), so it does not bind here;
// a binding 10.2 N, measured once, failed 443 of 501 NMPC solves on the figure-eight (IPOPT at
// its iteration limit, 145 ms each: the study's largest cost) and is not run.
constexpr double kThrustMax = 11.2;

// x1' = u - c1 sqrt(x1), x2' = c1 sqrt(x1) - c2 sqrt(x2), y = x2 (levels > 0).
class TwoTanksPlant final : public Plant {
 public:
  std::string name() const override { return "two-tanks"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  void Dynamics(double, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot(0) = u(0) - kC1 * std::sqrt(x(0));
    xdot(1) = kC1 * std::sqrt(x(0)) - kC2 * std::sqrt(x(1));
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double, const VectorConstRef& x, const VectorConstRef&, MatrixRef dfdx,
                         MatrixRef dfdu) const override {
    const double d1 = 0.5 * kC1 / std::sqrt(x(0));  // d(c1 sqrt(x1))/dx1
    const double d2 = 0.5 * kC2 / std::sqrt(x(1));
    dfdx << -d1, 0.0, d1, -d2;
    dfdu << 1.0, 0.0;
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { y(0) = x(1); }
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef&, MatrixRef dhdx) const override { dhdx << 0.0, 1.0; }

 private:
  static constexpr double kC1 = 0.5;
  static constexpr double kC2 = 0.4;
};

struct NrSetting {
  std::string name;
  ControlLaw law;
  bool box;
};

struct NmpcSetting {
  int horizon;
  double tolerance;
  int max_iterations;  // < 100: RTI-like, the iterate applied
  bool box;
};

// One plant of the comparison: its case (plant, target, loop, lookahead, NR horizon and gain),
// the box both controllers keep, and the NMPC's weights.
struct PlantCase {
  std::string name;  // "pendulum", "two tanks", "quadrotor circle", "quadrotor figure-eight"
  ClosedLoopCase base;
  InputLimits box;
  Vector output_weight;        // diag Q
  Vector input_change_weight;  // diag R
  Eigen::Index rmse_components;  // outputs in the RMSE: the quadrotor's position (3)
};

// A controller's run in the comparison's shape.
struct ComparisonRow {
  std::string plant;       // PlantCase::name
  std::string controller;  // "NR" or "NMPC"
  std::string setting;
  ClosedLoopCaseRun run;
  double rmse = 0.0;  // TrackingRmse over the case's window
  StepComputeStatistics compute;
  double mean_iterations = 0.0;
  int failures = 0;
  double box_violation = 0.0;
  nlohmann::json json;
};

ClosedLoopCase PendulumBase(bool quick) {
  const double t_final = quick ? kQuickRun : kFullRun;
  ClosedLoopCase c;
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(
      Vector::Constant(1, std::numbers::pi / 6), Vector::Constant(1, std::numbers::pi / 8), 1.0);
  c.predictor.horizon = kHorizonT;
  c.controller.gain = GainSchedule(kAlpha);
  c.simulation.loop.name = "euler";
  c.simulation.loop.step_size = kSamplePeriod;
  c.predictor.lookahead.name = "euler";
  c.predictor.lookahead.step_count.reset();
  c.predictor.lookahead.step_size = kLookaheadStep;
  c.simulation.sample_period = kSamplePeriod;
  c.simulation.output_step = kSamplePeriod;  // every sample recorded: every control step is timed
  c.simulation.t_final = t_final;
  c.error_window = {quick ? kQuickWindowStart : kWindowStart, t_final};
  return c;
}

InputLimits PendulumBox() { return SymmetricBox(Vector::Constant(1, kInputBound), kBarrierGamma); }

ClosedLoopCase TanksBase() {
  ClosedLoopCase c;
  c.plant = std::make_shared<const TwoTanksPlant>();
  c.reference = std::make_shared<const ConstantReference>(Vector::Constant(1, 1.0));
  c.predictor.horizon = kTanksT;
  c.controller.gain = GainSchedule(1.0);
  c.simulation.loop.name = "euler";
  c.simulation.loop.step_size = kTanksLoopStep;
  c.predictor.lookahead.name = "rk4";
  c.predictor.lookahead.step_count.reset();
  c.predictor.lookahead.step_size = kTanksLookaheadStep;
  c.simulation.sample_period = kTanksSamplePeriod;
  c.simulation.output_step = kTanksSamplePeriod;
  c.x0 = Vector::Constant(2, 0.5);
  c.u0 = Vector::Constant(1, 0.3);
  c.simulation.t_final = kTanksRun;
  c.error_window = {0.0, kTanksRun};
  return c;
}

InputLimits TanksBox() {
  InputLimits box;
  box.lower = Vector::Constant(1, kTanksPumpMin);
  box.upper = Vector::Constant(1, kTanksPumpMax);
  box.gamma = kBarrierGamma / 2.0;  // gamma h = 1 at 10 Hz: the barrier's Euler bound
  return box;
}

ClosedLoopCase QuadrotorBase(QuadrotorPath path, bool quick) {
  QuadrotorPathSettings settings;
  settings.path = path;
  settings.speed = kQuadSpeed;
  settings.t_final = quick ? kQuadQuickRun : kQuadRun;
  settings.window_start = quick ? 0.0 : kQuadWindowStart;
  ClosedLoopCase c = QuadrotorPathCase(settings);
  c.predictor.lookahead.step_count.reset();
  c.predictor.lookahead.step_size =
      c.predictor.horizon / settings.lookahead_steps;  // the same 20 steps over T
  c.simulation.output_step = settings.sample_period;
  return c;
}

// Thrust in [kThrustMin, kThrustMax], the body rates free.
InputLimits ThrustBox() {
  const double inf = std::numeric_limits<double>::infinity();
  InputLimits box;
  box.lower = (Vector(4) << kThrustMin, -inf, -inf, -inf).finished();
  box.upper = (Vector(4) << kThrustMax, inf, inf, inf).finished();
  box.gamma = kBarrierGamma;
  return box;
}

PlantCase QuadrotorCase(QuadrotorPath path, bool quick) {
  const std::string name = path == QuadrotorPath::kFigureEight ? "figure-eight" : "circle";
  // Q on the position (yaw lighter), R on the changes of thrust and rates.
  return {"quadrotor " + name, QuadrotorBase(path, quick), ThrustBox(),
          (Vector(4) << 100.0, 100.0, 100.0, 10.0).finished(), Vector::Constant(4, 1e-3), 3};
}

std::vector<PlantCase> PlantCases(bool quick) {
  std::vector<PlantCase> cases{{"pendulum", PendulumBase(quick), PendulumBox(),
                                Vector::Constant(1, 100.0), Vector::Constant(1, 1e-4), 1}};
  if (!quick) {
    cases.push_back({"two tanks", TanksBase(), TanksBox(), Vector::Constant(1, 100.0),
                     Vector::Constant(1, 0.01), 1});
    cases.push_back(QuadrotorCase(QuadrotorPath::kHorizontalCircle, quick));
  }
  cases.push_back(QuadrotorCase(QuadrotorPath::kFigureEight, quick));
  return cases;
}

std::vector<NrSetting> NrSettings(bool quick) {
  if (quick) return {{"paper law", ControlLaw::kPaper, false}};
  return {{"paper law", ControlLaw::kPaper, false},
          {"paper law + box", ControlLaw::kPaper, true},
          {"feed-forward law", ControlLaw::kFeedforward, false},
          {"feed-forward law + box", ControlLaw::kFeedforward, true}};
}

std::vector<NmpcSetting> NmpcSettings(bool quick) {
  if (quick) return {{10, 1e-6, 100, false}, {10, 1e-6, 1, false}};
  // (N = 20 at tol 1e-9, and one iteration without the box, measured before: the E of tol 1e-6
  // and of the converged free solve; left out to pay for the quadrotor.)
  return {{10, 1e-6, 100, true}, {20, 1e-6, 100, true}, {40, 1e-6, 100, true},
          {20, 1e-3, 100, true}, {20, 1e-6, 100, false}, {20, 1e-6, 1, true},
          {20, 1e-6, 2, true},   {20, 1e-6, 3, true}};
}

bool IsQuadrotor(const PlantCase& plant) { return plant.name.rfind("quadrotor", 0) == 0; }

// The pendulum runs every setting; the tanks N = 10 and 20 with the box and RTI-like with one
// iteration, and N = 20 without the box (N = 40 gave the E of N = 10 and 20); the quadrotor
// N = 20 and RTI-like with one iteration, with the box (quick: N = 10 converged; N = 10 in
// the full run, measured once, failed 265 of 501 solves on the circle at 115 ms each).
bool RunsOn(const PlantCase& plant, const NmpcSetting& s, bool quick) {
  if (plant.name == "pendulum") return true;
  if (quick) return s.max_iterations >= 100;
  const bool rti_one = s.max_iterations == 1;
  if (s.tolerance != 1e-6 || s.horizon > 20 || !(s.max_iterations >= 100 || rti_one)) return false;
  return plant.name == "two tanks" || (s.box && s.horizon == 20);
}

std::string NmpcSettingName(const NmpcSetting& s) {
  std::string name = "N = " + std::to_string(s.horizon);
  name += s.max_iterations < 100 ? ", " + std::to_string(s.max_iterations) + " it. (RTI-like)"
                                  : ", tol " + FormatNumber(s.tolerance);
  return name + (s.box ? " + box" : "");
}

// The NR run, then each of its control steps replayed and timed on a controller built alike.
ComparisonRow RunNr(const PlantCase& plant_case, const NrSetting& setting) {
  ClosedLoopCase c = plant_case.base;
  c.label = plant_case.name + ", NR, " + setting.name;
  c.controller.law = setting.law;
  if (setting.box) c.controller.input_limits = plant_case.box;
  ComparisonRow row{plant_case.name, "NR", setting.name, RunClosedLoopCase(c), 0.0, {}, 0.0,
                    0, 0.0, {}};
  Predictor predictor(*c.plant, c.predictor);
  NewtonFlowController controller(predictor, *c.reference, c.controller);
  row.compute = SummarizeStepCpu(TimeControllerSteps(controller, row.run.result));
  row.rmse = TrackingRmse(row.run.result, ErrorWindowOf(c), plant_case.rmse_components);
  row.box_violation =
      MaxLimitViolation(plant_case.box, row.run.result.states, row.run.result.inputs);
  row.json = ClosedLoopCaseToJson(row.run);
  return row;
}

ComparisonRow RunNmpc(const PlantCase& plant_case, const NmpcSetting& setting) {
  ClosedLoopCase c = plant_case.base;
  c.label = plant_case.name + ", NMPC, " + NmpcSettingName(setting);
  NmpcOptions options;
  options.horizon_steps = setting.horizon;
  options.output_weight = plant_case.output_weight;
  options.input_change_weight = plant_case.input_change_weight;
  options.tolerance = setting.tolerance;
  options.max_iterations = setting.max_iterations;
  options.accept_iteration_limit = setting.max_iterations < 100;
  options.hessian = "gauss-newton";
  if (setting.box) {
    options.input_lower = plant_case.box.lower;
    options.input_upper = plant_case.box.upper;
  }
  const NmpcCaseRun nmpc = RunNmpcCase(c, options);
  ComparisonRow row{plant_case.name, "NMPC", NmpcSettingName(setting),
                    AsClosedLoopCaseRun(nmpc), 0.0, {}, 0.0, 0, 0.0, NmpcCaseRunToJson(nmpc)};
  std::vector<double> cpu;
  for (const NmpcSolveRecord& solve : nmpc.run.solves) cpu.push_back(solve.cpu_seconds);
  row.compute = SummarizeStepCpu(cpu);
  row.rmse = TrackingRmse(row.run.result, ErrorWindowOf(c), plant_case.rmse_components);
  row.mean_iterations = nmpc.run.compute.mean_iterations;
  row.failures = nmpc.run.compute.failures;
  row.box_violation =
      MaxLimitViolation(plant_case.box, row.run.result.states, row.run.result.inputs);
  return row;
}

nlohmann::json ComputeJson(const StepComputeStatistics& compute) {
  return {{"steps", compute.steps},
          {"median_cpu_us", compute.median_cpu_us},
          {"p95_cpu_us", compute.p95_cpu_us},
          {"p99_cpu_us", compute.p99_cpu_us},
          {"max_cpu_us", compute.max_cpu_us}};
}

// The follow-up papers' figures (other plants, machines and loops), for the report.
nlohmann::json PublishedFigures() {
  return nlohmann::json::array(
      {{{"source", "published"}, {"plant", "quadrotor (flights, x86)"},
        {"nr_ms_per_step", "0.5-0.9"}, {"nmpc", "acados NMPC"}, {"nmpc_ms_per_step", "2.2-2.4"},
        {"nr_position_rmse_m", "0.18-0.29"}, {"nmpc_position_rmse_m", "0.41-0.75"}},
       {{"source", "published"}, {"plant", "blimp"}, {"nr_ms_per_step", "1.3-1.5"},
        {"nmpc", "NMPC"}, {"nmpc_ms_per_step", "20-34"}}});
}

void PrintTable(const std::string& study, const std::vector<ComparisonRow>& rows) {
  std::printf("%s: E and RMSE over the window, CPU us per control step\n", study.c_str());
  std::printf("%-22s %-5s %-32s %11s %11s %9s %9s %9s %9s %9s %9s %7s %5s\n", "case", "ctrl",
              "setting", "E", "RMSE", "peak|u|", "violation", "median", "p95", "p99", "max",
              "iter", "fail");
  for (const ComparisonRow& row : rows) {
    std::printf("%-22s %-5s %-32s %11.5g %11.5g %9.4g %9.3g %9.1f %9.1f %9.1f %9.1f %7.2f %5d\n",
                row.plant.c_str(), row.controller.c_str(), row.setting.c_str(),
                row.run.metrics.error_integral, row.rmse, row.run.metrics.peak_abs_input,
                row.box_violation, row.compute.median_cpu_us,
                row.compute.p95_cpu_us, row.compute.p99_cpu_us, row.compute.max_cpu_us,
                row.mean_iterations, row.failures);
  }
}

// E (or the RMSE) against the median CPU per step: one point per controller and setting, the
// axes padded so that no point sits on the frame.
Figure ErrorComputePanel(const std::vector<ComparisonRow>& rows, const std::string& plant,
                         bool rmse) {
  Figure figure;
  figure.title = plant + ": " + (rmse ? "RMSE" : "E") + " against CPU per step";
  figure.x_label = "median CPU per control step (us)";
  figure.y_label = rmse ? "RMSE over the window" : "E = int ||r - y|| dt over the window";
  figure.log_x = true;
  figure.log_y = true;
  figure.legend = LegendPosition::kBelow;  // on both panels of a row, so they keep one height
  std::vector<double> xs, ys;
  for (const ComparisonRow& row : rows) {
    if (row.plant != plant) continue;
    const double y = rmse ? row.rmse : row.run.metrics.error_integral;
    Series point;
    point.label = row.controller + ", " + row.setting;
    point.x = {row.compute.median_cpu_us};
    point.y = {y > 0.0 ? y : std::nan("")};
    point.style = "points";
    point.color = row.controller == "NR" ? "#0072b2" : "#d55e00";  // blue NR, vermilion NMPC
    figure.series.push_back(point);
    xs.push_back(point.x[0]);
    ys.push_back(point.y[0]);
  }
  figure.x_range = PaddedAxisRange(xs, true);
  figure.y_range = PaddedAxisRange(ys, true);
  return figure;
}

// A row per case: E, then the RMSE (the same points). Log axes.
MultiPanelFigure ErrorComputeFigure(const std::vector<ComparisonRow>& rows,
                                    const std::vector<PlantCase>& plants) {
  MultiPanelFigure figure;
  figure.title = "NR (blue) against NMPC (vermilion): tracking error against compute per step";
  figure.columns = 2;
  for (const PlantCase& plant : plants) {
    for (bool rmse : {false, true}) figure.panels.push_back(ErrorComputePanel(rows, plant.name, rmse));
  }
  return figure;
}

// The pendulum's angle and input, the selected settings.
MultiPanelFigure TrajectoryFigure(const std::vector<ComparisonRow>& all_rows) {
  std::vector<ComparisonRow> rows;
  for (const ComparisonRow& row : all_rows) {
    if (row.plant == "pendulum") rows.push_back(row);
  }
  MultiPanelFigure figure;
  figure.title = "Pendulum sine (Fig. 5): NR against NMPC, 100 Hz";
  Figure angle, input;
  angle.title = "angle x1 and target r";
  angle.x_label = input.x_label = "time t (s)";
  angle.y_label = "x1 (rad)";
  input.title = "input u (axis clipped to [-5, 5]: the free laws peak at 36 and 390)";
  input.y_range = AxisRange{-5.0, 5.0};
  input.y_label = "u";
  angle.legend = input.legend = LegendPosition::kBelow;
  Series reference = ReferenceSeries(rows.front().run, "target r(t)");
  reference.style = "dashdot";
  reference.color = "#000000";
  angle.series.push_back(reference);
  for (const ComparisonRow& row : rows) {
    const bool shown = row.setting == "paper law" || row.setting == "feed-forward law + box" ||
                       row.setting.rfind("N = 20, tol 1e-06 + box", 0) == 0 ||
                       row.setting == "N = 20, 1 it. (RTI-like) + box" ||
                       row.setting.rfind("N = 10", 0) == 0;
    if (!shown) continue;
    const std::string label = row.controller + ", " + row.setting;
    angle.series.push_back(OutputSeries(row.run, label));
    Series u;
    u.label = label;
    u.x = row.run.result.time;
    u.y.assign(row.run.result.inputs.col(0).data(),
               row.run.result.inputs.col(0).data() + row.run.result.inputs.rows());
    input.series.push_back(u);
  }
  figure.panels = {angle, input};
  return figure;
}

// The tanks' level and pump, every setting.
MultiPanelFigure TanksFigure(const std::vector<ComparisonRow>& rows) {
  MultiPanelFigure figure;
  figure.title = "Two tanks: NR against NMPC, 10 Hz, pump in [0.1, 0.6] where boxed";
  Figure level, pump;
  level.title = "level of tank 2 (target 1)";
  pump.title = "pump u";
  level.x_label = pump.x_label = "time t (s)";
  level.y_label = "x2";
  pump.y_label = "u";
  level.legend = pump.legend = LegendPosition::kBelow;
  for (const ComparisonRow& row : rows) {
    if (row.plant != "two tanks") continue;
    const std::string label = row.controller + ", " + row.setting;
    level.series.push_back(OutputSeries(row.run, label));
    Series u;
    u.label = label;
    u.x = row.run.result.time;
    u.y.assign(row.run.result.inputs.col(0).data(),
               row.run.result.inputs.col(0).data() + row.run.result.inputs.rows());
    pump.series.push_back(u);
  }
  figure.panels = {level, pump};
  return figure;
}

Series PlaneSeries(const Matrix& values, const std::string& label) {
  Series s;
  s.label = label;
  for (Eigen::Index i = 0; i < values.rows(); ++i) {
    s.x.push_back(values(i, 0));
    s.y.push_back(values(i, 1));
  }
  return s;
}

// A colour per setting (the same in every panel), NR solid, NMPC dashed.
void StyleSetting(Series& series, std::size_t setting, const std::string& controller) {
  static const char* const kColors[] = {"#e69f00", "#56b4e9", "#009e73", "#0072b2",
                                        "#d55e00", "#cc79a7", "#999999", "#882255"};
  series.color = kColors[setting % std::size(kColors)];
  series.style = controller == "NR" ? "lines" : "dashed";
}

// The quadrotor cases: top views of the paths against the target, and the figure-eight's
// thrust against its box.
MultiPanelFigure QuadrotorFigure(const std::vector<ComparisonRow>& rows,
                                 const std::vector<PlantCase>& plants) {
  MultiPanelFigure figure;
  figure.title = "Quadrotor at " + FormatNumber(kQuadSpeed) +
                 " m/s: NR against NMPC, 100 Hz, thrust in [" + FormatNumber(kThrustMin) +
                 ", " + FormatNumber(kThrustMax) + "] N where boxed";
  Figure thrust;
  thrust.title = "figure-eight: thrust F";
  thrust.x_label = "time t (s)";
  thrust.y_label = "F (N)";
  thrust.legend = LegendPosition::kBelow;
  thrust.vary_dash_types = false;
  for (const PlantCase& plant : plants) {
    if (!IsQuadrotor(plant)) continue;
    Figure top;
    top.title = plant.name + ", top view";
    top.x_label = "x (m)";
    top.y_label = "y (m)";
    top.equal_aspect = true;
    top.legend = LegendPosition::kBelow;
    top.vary_dash_types = false;
    std::size_t setting = 0;
    for (const ComparisonRow& row : rows) {
      if (row.plant != plant.name) continue;
      if (top.series.empty()) {
        Series target = PlaneSeries(row.run.result.references, "target");
        target.style = "dotted";
        target.color = "#000000";
        top.series.push_back(target);
      }
      const std::string label = row.controller + ", " + row.setting;
      top.series.push_back(PlaneSeries(row.run.result.outputs, label));
      StyleSetting(top.series.back(), setting++, row.controller);
      if (plant.name != "quadrotor figure-eight") continue;
      if (thrust.series.empty()) {
        const double t0 = row.run.result.time.front(), t1 = row.run.result.time.back();
        thrust.series.push_back({"thrust box", {t0, t1}, {kThrustMin, kThrustMin}, "dotted",
                                 "#000000", 1.5});
        thrust.series.push_back({"", {t0, t1}, {kThrustMax, kThrustMax}, "dotted", "#000000",
                                 1.5});
      }
      Series u = top.series.back();
      u.label = "";  // the top view's legend names the settings
      u.x = row.run.result.time;
      u.y.assign(row.run.result.inputs.col(0).data(),
                 row.run.result.inputs.col(0).data() + row.run.result.inputs.rows());
      thrust.series.push_back(u);
    }
    figure.panels.push_back(top);
  }
  std::vector<double> forces;  // every thrust and the box: none on the frame
  for (const Series& series : thrust.series) forces.insert(forces.end(), series.y.begin(), series.y.end());
  thrust.y_range = PaddedAxisRange(forces, false);
  if (!thrust.series.empty()) figure.panels.push_back(thrust);
  return figure;
}

// Every shared flag would change one side of the comparison only, or the case both share.
int Run(const StudyOptions& options) {
  const std::vector<PlantCase> plants = PlantCases(options.quick);
  std::vector<ComparisonRow> rows;
  for (const PlantCase& plant : plants) {
    for (const NrSetting& setting : NrSettings(options.quick)) {
      rows.push_back(RunNr(plant, setting));
    }
    for (const NmpcSetting& setting : NmpcSettings(options.quick)) {
      if (!RunsOn(plant, setting, options.quick)) continue;
      std::fprintf(stderr, "[%s] %s: NMPC %s\n", options.study.c_str(), plant.name.c_str(),
                   NmpcSettingName(setting).c_str());
      rows.push_back(RunNmpc(plant, setting));
    }
  }
  JsonSummary summary(options.study, options.command_line);
  summary.root()["options"] = options.ToJson();
  summary.root()["published"] = PublishedFigures();
  std::vector<ClosedLoopCaseRun> runs;
  for (ComparisonRow& row : rows) {
    nlohmann::json json = row.json;
    json["params"]["controller"] = row.controller;
    json["params"]["case"] = row.plant;
    json["params"]["setting"] = row.setting;
    json["metrics"]["compute_per_step"] = ComputeJson(row.compute);
    json["metrics"]["mean_ipopt_iterations"] = row.mean_iterations;
    json["metrics"]["failures"] = row.failures;
    json["metrics"]["box_violation"] = row.box_violation;
    json["metrics"]["rmse"] = row.rmse;
    summary.AddCase(json);
    runs.push_back(row.run);
  }
  PrintTable(options.study, rows);
  const std::vector<std::string> csv = WriteCaseCsvFiles(runs, options.out);
  RenderOptions wide;
  wide.width = 1600;
  wide.height = 700;
  // Its legends (one entry per controller and setting) go below the plots: a taller canvas
  // keeps the plots their height.
  RenderOptions tall = wide;
  tall.height = 1150;
  RenderOptions rows_of_cases = wide;  // 2 columns, a row of 650 per case (legends below)
  rows_of_cases.height = 100 + 650 * static_cast<int>(plants.size());
  RenderFigure(ErrorComputeFigure(rows, plants), options.out / "nmpc_comparison_error_compute",
               rows_of_cases);
  RenderFigure(TrajectoryFigure(rows), options.out / "nmpc_comparison_trajectories", wide);
  std::vector<std::string> figures{"nmpc_comparison_error_compute",
                                   "nmpc_comparison_trajectories"};
  if (!options.quick) {
    RenderFigure(TanksFigure(rows), options.out / "nmpc_comparison_two_tanks", wide);
    figures.push_back("nmpc_comparison_two_tanks");
  }
  RenderFigure(QuadrotorFigure(rows, plants), options.out / "nmpc_comparison_quadrotor", tall);
  figures.push_back("nmpc_comparison_quadrotor");
  summary.root()["outputs"] = OutputFilesJson(figures, csv);
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  StudyDescription description{"nmpc_comparison",
                   "NR against NMPC: the Newton-Raphson flow controller (paper and feed-forward "
                   "laws, with and without the barrier-kept box) and the tracking NMPC over "
                   "IPOPT (horizons, tolerances, RTI-like iteration limits) on the pendulum-sine "
                   "case of Fig. 5, the two tanks and the quadrotor circle and figure-eight "
                   "(thrust box), the same plant, lookahead integrator and loop; E, RMSE, "
                   "peak |u|, box violation and CPU per control step.",
                   nullptr, nullptr};
  // The NR and the NMPC run fixed settings on the same loop and lookahead: every settings flag
  // is refused.
  description.setting_groups = {};
  description.settings_refused_why = "nmpc_comparison runs its fixed settings (the NR and the "
                                     "NMPC on the same loop and lookahead; see --help)";
  return RunStudy(argc, argv, description, Run);
}
