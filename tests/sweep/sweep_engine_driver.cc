// sweep_engine_driver OUT.csv CHECKPOINT [--points N] [--threads N] [--sleep-ms M] [--t-final S]
//
// The sweep engine on a built-in case, for the engine's process-level tests and the speed
// benchmark: the pendulum_sine case (Euler loop dt = 0.01, Euler lookahead with 100 steps) over
// T = lin:0.1:1.5:N/2 x alpha = 1,8 (N points), each point's error integral and final output.
// Under mpirun (built with lookahead::sweep_mpi) the points are spread over the ranks, rank 0
// writing. --sleep-ms adds a pause per point (to give a kill time to land mid-sweep). Prints
// "computed C resumed R ranks K threads T" on stdout; exit 0, 2 on bad arguments.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/sweep/mpi_launch.h"
#include "lookahead/sweep/sweep_runner.h"
#include "lookahead/sweep/sweep_table.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#ifdef LOOKAHEAD_SWEEP_WITH_MPI
#include "lookahead/sweep/mpi_sweep_runner.h"
#endif

namespace {

using namespace lookahead;

struct DriverOptions {
  std::string out;
  std::string checkpoint;
  long points = 40;
  int threads = 1;
  int sleep_ms = 0;
  double t_final = 5.0;
};

std::optional<DriverOptions> Parse(int argc, char** argv) {
  if (argc < 3) return std::nullopt;
  DriverOptions options{argv[1], argv[2]};
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const std::string value = argv[i + 1];
    if (flag == "--points") options.points = std::stol(value);
    else if (flag == "--threads") options.threads = std::stoi(value);
    else if (flag == "--sleep-ms") options.sleep_ms = std::stoi(value);
    else if (flag == "--t-final") options.t_final = std::stod(value);
    else return std::nullopt;
  }
  if (argc % 2 == 0 || options.points < 2 || options.points % 2 != 0) return std::nullopt;
  return options;
}

SweepRow Evaluate(const SweepPoint& point, const DriverOptions& options) {
  ClosedLoopCase c;
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(
      Vector::Constant(1, M_PI / 6.0), Vector::Constant(1, M_PI / 8.0), 1.0);
  c.predictor.horizon = *point.Find("T")->number;
  c.controller.gain = GainSchedule(*point.Find("alpha")->number);
  c.simulation.t_final = options.t_final;
  c.error_window = {0.0, options.t_final};
  if (options.sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(options.sleep_ms));
  const ClosedLoopCaseRun run = RunClosedLoopCase(c);
  SweepRow row;
  row.values = {run.metrics.error_integral, run.metrics.final_output(0)};
  if (run.metrics.diverged) {
    row.status = kSweepDiverged;
    row.reason = run.result.divergence_reason;
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef LOOKAHEAD_SWEEP_WITH_MPI
  std::optional<MpiSession> session;
  if (MpiLaunchedWorldSize() > 0) session.emplace(argc, argv);
#endif
  const std::optional<DriverOptions> options = Parse(argc, argv);
  if (!options) {
    std::cerr << "usage: sweep_engine_driver OUT.csv CHECKPOINT [--points EVEN_N] [--threads N] "
                 "[--sleep-ms M] [--t-final S]\n";
    return 2;
  }
  const SweepGrid grid({ParseSweepAxis("T=lin:0.1:1.5:" + std::to_string(options->points / 2)),
                        ParseSweepAxis("alpha=1,8")},
                       SweepCombination::kProduct);
  SweepRunOptions run;
  run.threads = options->threads;
  run.checkpoint = options->checkpoint;
  run.fingerprint = "sweep_engine_driver " + grid.Describe() + " t_final " +
                    FormatSweepNumber(options->t_final);
  run.progress = &std::cerr;
  const auto evaluate = [&](const SweepPoint& point) { return Evaluate(point, *options); };
  SweepResult result;
#ifdef LOOKAHEAD_SWEEP_WITH_MPI
  if (session) {
    result = RunSweepMpi(*session, grid, 2, evaluate, run);
    if (session->rank() != 0) return 0;
  } else {
    result = RunSweep(grid, 2, evaluate, run);
  }
#else
  result = RunSweep(grid, 2, evaluate, run);
#endif
  WriteSweepCsv(options->out, grid, {"error_integral", "final_output"}, result.rows);
  std::filesystem::remove(options->checkpoint);
  std::cout << "computed " << result.computed << " resumed " << result.resumed << " ranks "
            << result.ranks << " threads " << result.threads << "\n";
  return 0;
}
