#pragma once
/// @file
/// Compute per control step of an NMPC run: CPU time percentiles, IPOPT iterations, failures.

#include <string>
#include <utility>
#include <vector>

namespace lookahead {

/// Over the solves of a run; the CPU percentiles are SummarizeStepCpu's (nearest rank).
struct NmpcComputeStatistics {
  int solves = 0;
  double median_cpu_us = 0.0;  ///< CPU microseconds per solve (NmpcSolveReport::cpu_seconds)
  double p95_cpu_us = 0.0;
  double p99_cpu_us = 0.0;
  double max_cpu_us = 0.0;
  double mean_iterations = 0.0;  ///< IPOPT iterations per solve
  int max_iterations = 0;
  int failures = 0;         ///< solves whose input was not applied (the previous one held)
  int budget_exceeded = 0;  ///< of those, stopped by the time budget
  int iteration_limited = 0;  ///< applied after stopping at max_iterations (accepted)
  /// IPOPT's return status names with their counts, in order of first appearance.
  std::vector<std::pair<std::string, int>> statuses;
};

/// One solve as the statistics see it.
struct NmpcSolveRecord {
  double cpu_seconds = 0.0;
  int iterations = 0;
  bool applied = false;
  bool budget_exceeded = false;
  bool iteration_limited = false;
  std::string status;
};

/// The statistics of the solves (all zero for none).
NmpcComputeStatistics SummarizeNmpcSolves(const std::vector<NmpcSolveRecord>& solves);

}  // namespace lookahead
