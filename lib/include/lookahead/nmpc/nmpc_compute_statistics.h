#pragma once
/// @file
/// Compute per control step of an NMPC run: CPU time percentiles, IPOPT iterations, failures.

#include <string>
#include <utility>
#include <vector>

namespace lookahead {

/// Over the solves of a run; the CPU percentiles are SummarizeStepCpu's (nearest rank).
struct NmpcComputeStatistics {
  /// The number of solves (one per sample in SimulateNmpc).
  int solves = 0;
  double median_cpu_us = 0.0;  ///< CPU microseconds per solve (NmpcSolveReport::cpu_seconds)
  /// The 95th percentile of the CPU time per solve, microseconds.
  double p95_cpu_us = 0.0;
  /// The 99th percentile of the CPU time per solve, microseconds.
  double p99_cpu_us = 0.0;
  /// The longest solve, CPU microseconds.
  double max_cpu_us = 0.0;
  double mean_iterations = 0.0;  ///< IPOPT iterations per solve
  /// The most IPOPT iterations of one solve.
  int max_iterations = 0;
  int failures = 0;         ///< solves whose input was not applied (the previous one held)
  int budget_exceeded = 0;  ///< of those, stopped by the time budget
  int iteration_limited = 0;  ///< applied after stopping at max_iterations (accepted)
  /// IPOPT's return status names with their counts, in order of first appearance.
  std::vector<std::pair<std::string, int>> statuses;
};

/// One solve as the statistics see it: the fields of its NmpcSolveReport that they count.
struct NmpcSolveRecord {
  /// This thread's CPU time of the solve, s (>= 0).
  double cpu_seconds = 0.0;
  /// IPOPT iterations of the solve.
  int iterations = 0;
  /// True when its u_0 was applied; false: the previous input was held (a failure).
  bool applied = false;
  /// True when IPOPT stopped at NmpcOptions::time_budget or the solve ran over it.
  bool budget_exceeded = false;
  /// True when IPOPT stopped at max_iterations and the iterate was applied all the same.
  bool iteration_limited = false;
  /// IPOPT's return status name, e.g. "Solve_Succeeded".
  std::string status;
};

/// The statistics of the solves (all zero for none).
NmpcComputeStatistics SummarizeNmpcSolves(const std::vector<NmpcSolveRecord>& solves);

}  // namespace lookahead
