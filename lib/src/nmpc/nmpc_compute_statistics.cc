#include "lookahead/nmpc/nmpc_compute_statistics.h"

#include <algorithm>
#include <utility>

#include "lookahead/simulation/step_compute_statistics.h"

namespace lookahead {

NmpcComputeStatistics SummarizeNmpcSolves(const std::vector<NmpcSolveRecord>& solves) {
  NmpcComputeStatistics statistics;
  statistics.solves = static_cast<int>(solves.size());
  if (solves.empty()) return statistics;
  std::vector<double> seconds;
  seconds.reserve(solves.size());
  double iterations = 0.0;
  for (const NmpcSolveRecord& solve : solves) {
    seconds.push_back(solve.cpu_seconds);
    iterations += solve.iterations;
    statistics.max_iterations = std::max(statistics.max_iterations, solve.iterations);
    if (!solve.applied) ++statistics.failures;
    if (solve.budget_exceeded) ++statistics.budget_exceeded;
    if (solve.iteration_limited) ++statistics.iteration_limited;
    auto known = std::find_if(statistics.statuses.begin(), statistics.statuses.end(),
                              [&](const auto& entry) { return entry.first == solve.status; });
    if (known == statistics.statuses.end()) {
      statistics.statuses.emplace_back(solve.status, 1);
    } else {
      ++known->second;
    }
  }
  const StepComputeStatistics cpu = SummarizeStepCpu(std::move(seconds));
  statistics.median_cpu_us = cpu.median_cpu_us;
  statistics.p95_cpu_us = cpu.p95_cpu_us;
  statistics.p99_cpu_us = cpu.p99_cpu_us;
  statistics.max_cpu_us = cpu.max_cpu_us;
  statistics.mean_iterations = iterations / static_cast<double>(solves.size());
  return statistics;
}

}  // namespace lookahead
