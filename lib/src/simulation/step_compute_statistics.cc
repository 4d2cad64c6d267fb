#include "lookahead/simulation/step_compute_statistics.h"

#include <algorithm>
#include <cmath>

#include "lookahead/core/thread_cpu_time.h"

namespace lookahead {
namespace {

// The p-th percentile by nearest rank of sorted values (size >= 1), 0 < p <= 1.
double NearestRankOf(const std::vector<double>& sorted, double p) {
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

}  // namespace

StepComputeStatistics SummarizeStepCpu(std::vector<double> cpu_seconds) {
  StepComputeStatistics statistics;
  statistics.steps = static_cast<int>(cpu_seconds.size());
  if (cpu_seconds.empty()) return statistics;
  for (double& value : cpu_seconds) value *= 1e6;
  std::sort(cpu_seconds.begin(), cpu_seconds.end());
  const std::size_t middle = cpu_seconds.size() / 2;
  statistics.median_cpu_us = cpu_seconds.size() % 2 == 1
                                 ? cpu_seconds[middle]
                                 : 0.5 * (cpu_seconds[middle - 1] + cpu_seconds[middle]);
  statistics.p95_cpu_us = NearestRankOf(cpu_seconds, 0.95);
  statistics.p99_cpu_us = NearestRankOf(cpu_seconds, 0.99);
  statistics.max_cpu_us = cpu_seconds.back();
  return statistics;
}

std::vector<double> TimeControllerSteps(NewtonFlowController& controller,
                                        const SimulationResult& result) {
  std::vector<double> cpu_seconds;
  cpu_seconds.reserve(result.time.size());
  Vector rate(result.inputs.cols());
  for (std::size_t i = 0; i < result.time.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    const Vector x = result.states.row(row).transpose();
    const Vector u = result.inputs.row(row).transpose();
    const double start = ThreadCpuSeconds();
    controller.InputRate(result.time[i], x, u, rate);
    cpu_seconds.push_back(ThreadCpuSeconds() - start);
  }
  return cpu_seconds;
}

}  // namespace lookahead
