#include "lookahead/nmpc/nmpc_compute_statistics.h"

#include <algorithm>
#include <cmath>

namespace lookahead {
namespace {

// The p-th percentile by nearest rank of sorted values (size >= 1), 0 < p <= 1.
double NearestRank(const std::vector<double>& sorted, double p) {
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

}  // namespace

NmpcComputeStatistics SummarizeNmpcSolves(const std::vector<NmpcSolveRecord>& solves) {
  NmpcComputeStatistics statistics;
  statistics.solves = static_cast<int>(solves.size());
  if (solves.empty()) return statistics;
  std::vector<double> micros;
  micros.reserve(solves.size());
  double iterations = 0.0;
  for (const NmpcSolveRecord& solve : solves) {
    micros.push_back(1e6 * solve.cpu_seconds);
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
  std::sort(micros.begin(), micros.end());
  const std::size_t middle = micros.size() / 2;
  statistics.median_cpu_us = micros.size() % 2 == 1 ? micros[middle]
                                                    : 0.5 * (micros[middle - 1] + micros[middle]);
  statistics.p95_cpu_us = NearestRank(micros, 0.95);
  statistics.p99_cpu_us = NearestRank(micros, 0.99);
  statistics.max_cpu_us = micros.back();
  statistics.mean_iterations = iterations / static_cast<double>(solves.size());
  return statistics;
}

}  // namespace lookahead
