#pragma once
/// @file
/// Compute per control step: percentiles of per-step CPU times, and the Newton-flow
/// controller's steps of a recorded run timed one by one.

#include <vector>

#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/simulation/simulation_result.h"

namespace lookahead {

/// Over the steps of a run. Percentiles by nearest rank on the sorted times: the p-th is the
/// ceil(p s)-th smallest of s steps; the median is the middle one (the mean of the two middle
/// ones for even s). All zero for no steps.
struct StepComputeStatistics {
  /// s, the number of steps (of CPU times given).
  int steps = 0;
  double median_cpu_us = 0.0;  ///< CPU microseconds per step
  /// The 95th percentile, CPU microseconds.
  double p95_cpu_us = 0.0;
  /// The 99th percentile, CPU microseconds.
  double p99_cpu_us = 0.0;
  /// The longest step, CPU microseconds.
  double max_cpu_us = 0.0;
};

/// The statistics of per-step CPU times given in seconds.
StepComputeStatistics SummarizeStepCpu(std::vector<double> cpu_seconds);

/// This thread's CPU time of controller.InputRate(t_i, x_i, u_i) at every recorded sample of
/// `result` (each call timed on its own; the controller's lookahead statistics grow by them):
/// the control steps of a sampled-data run recorded at every sample, replayed.
/// @throws as NewtonFlowController::InputRate.
std::vector<double> TimeControllerSteps(NewtonFlowController& controller,
                                        const SimulationResult& result);

}  // namespace lookahead
