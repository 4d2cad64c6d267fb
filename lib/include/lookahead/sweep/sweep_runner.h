#pragma once
/// @file
/// Runs a sweep on the threads of one process: every grid point goes through the caller's
/// evaluator, `SweepRow Evaluate(const SweepPoint&)`, and the rows come back in grid order
/// whatever the number of threads. With a checkpoint, finished rows are appended as they
/// arrive and a restart computes only the missing points. The MPI runner
/// (lookahead/sweep/mpi_sweep_runner.h, target lookahead::sweep_mpi) shares these pieces.

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "lookahead/sweep/sweep_collector.h"
#include "lookahead/sweep/sweep_grid.h"
#include "lookahead/sweep/sweep_row.h"
#include "lookahead/sweep/sweep_work_queue.h"

namespace lookahead {

/// Evaluates one point. Called from several threads at once: it must not share mutable state
/// between calls (build the case, plant and integrators inside). A point that fails may
/// throw: EvaluateSweepPoint turns the exception into a "failed" row.
using SweepEvaluator = std::function<SweepRow(const SweepPoint&)>;

/// evaluate(point) with the row's index set to the point's, or, when it throws, a "failed"
/// row with NaN values and the exception's message as its reason (never throws, so one bad
/// point never aborts a sweep). A row with a number of values other than value_count is a
/// "failed" row too (the evaluator's bug named in the reason). An evaluation stopped by the
/// installed interruption check (InterruptedError, core/interruption.h) is an "interrupted"
/// row (kSweepInterrupted), told from a failure; its values are NaN.
SweepRow EvaluateSweepPoint(const SweepEvaluator& evaluate, const SweepPoint& point,
                            std::size_t value_count);

/// What one evaluation thread did (for load balance: per-thread busy time and the tail).
struct SweepWorkerStats {
  std::size_t points = 0;      ///< points evaluated
  double busy_seconds = 0.0;   ///< wall time inside the evaluator
  double cpu_seconds = 0.0;    ///< the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), all of it
  double end_seconds = 0.0;    ///< when the thread found no more work, from the threads' start
};

/// Threads that take indices from a queue until it is closed and empty, evaluate them and
/// hand each row to `deliver` (called from the worker threads; it must be thread-safe).
class SweepWorkers {
 public:
  /// Starts `threads` (>= 1) threads. The arguments are referenced: they must outlive Join().
  SweepWorkers(const SweepGrid& grid, std::size_t value_count, const SweepEvaluator& evaluate,
               SweepWorkQueue& queue, int threads,
               std::function<void(SweepRow)> deliver);
  /// Joins the threads (after the queue was closed).
  ~SweepWorkers();
  SweepWorkers(const SweepWorkers&) = delete;
  SweepWorkers& operator=(const SweepWorkers&) = delete;

  /// Waits until every thread has finished. An exception thrown by `deliver` stops its thread
  /// and is rethrown here.
  void Join();
  /// True when every thread has returned.
  bool finished() const;
  /// Each thread's figures (complete once Join() returned).
  std::vector<SweepWorkerStats> stats() const;

 private:
  void Work(std::size_t t, const SweepGrid& grid, std::size_t value_count,
            const SweepEvaluator& evaluate, SweepWorkQueue& queue,
            const std::function<void(SweepRow)>& deliver);

  std::vector<std::thread> threads_;
  std::vector<std::exception_ptr> errors_;
  std::vector<char> done_;
  std::vector<SweepWorkerStats> stats_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
};

/// The default number of threads: the cores this process may run on (its CPU affinity mask,
/// which `taskset` or an MPI launcher's binding narrows; std::thread::hardware_concurrency
/// where the mask cannot be read), at least 1.
int DefaultSweepThreads();

/// The most threads a sweep process starts: far beyond any machine's cores, below the point
/// where creating them would fail or exhaust memory.
inline constexpr int kMaxSweepThreads = 4096;

/// @throws std::invalid_argument "threads = 1000000000; must be >= 0 and <= 4096" (0: the
///   default, DefaultSweepThreads()).
void ValidateSweepThreads(int threads);

/// Settings of RunSweep.
struct SweepRunOptions {
  int threads = 0;  ///< 0 to kMaxSweepThreads; 0: DefaultSweepThreads()
  /// The checkpoint file; none: no checkpoint (nothing survives a kill).
  std::optional<std::filesystem::path> checkpoint;
  /// Identifies the sweep in the checkpoint (case, grid, what is computed).
  std::string fingerprint;
  std::ostream* progress = nullptr;  ///< progress lines when set (e.g. &std::cerr)
  std::string label = "sweep";       ///< the progress lines' prefix
};

/// The rows of a sweep and how they were obtained.
struct SweepResult {
  std::vector<SweepRow> rows;  ///< one per grid point, in grid order
  std::size_t resumed = 0;     ///< rows read from the checkpoint
  std::size_t computed = 0;    ///< rows computed by this run
  /// Threads started: the threads asked for (or the default), at most one per missing point.
  int threads = 0;
  int ranks = 1;               ///< MPI ranks used (1 here)
  /// This process's evaluation threads (under MPI: this rank's), for the load-balance line.
  std::vector<SweepWorkerStats> workers;
};

/// "[sweep] rank 0: 2 threads, 1000 + 1000 points, busy 6.81 + 6.79 s (CPU 6.80 + 6.78 s),
/// first idle at 6.90 s, last at 6.91 s": what each thread did, and the tail (the time the
/// busiest thread ran on after the first one found no more work). Empty without workers.
std::string SweepWorkersLine(const std::string& label, int rank,
                             const std::vector<SweepWorkerStats>& workers);

/// Evaluates every grid point missing from the checkpoint on options.threads threads. The
/// checkpoint file is kept: the caller deletes it once its outputs are written.
/// @param value_count the number of values every row has (the evaluator's columns).
/// @throws std::invalid_argument when threads < 0; SweepCheckpointMismatch; std::runtime_error
///   when the checkpoint cannot be written.
/// @param grid the points.
/// @param evaluate the row of a point, called on several threads at once.
/// @param options threads, checkpoint and progress.
SweepResult RunSweep(const SweepGrid& grid, std::size_t value_count,
                     const SweepEvaluator& evaluate, const SweepRunOptions& options);

}  // namespace lookahead
