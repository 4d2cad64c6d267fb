#pragma once
// The performance study's generated-controller rows: the generated controller's step
// (codegen/loaded_controller.h: generated, compiled by the system C compiler, loaded with
// dlopen) against the library's sampled-data step (NewtonFlowController::InputRate) on the same
// case, at the same (t, x, u) samples of the case's own run; and the latency of single
// generated steps. Included by performance.cc only (lookahead::codegen built).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "lookahead/codegen/controller_c_source.h"
#include "lookahead/codegen/loaded_controller.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/quadrotor_path_case.h"
#include "lookahead/systems/inverted_pendulum_plant.h"

namespace lookahead::performance {

/// One case, its library controller, its sampled run and its loaded generated controller.
struct ControllerStepCase {
  std::string name;  ///< "pendulum-sine" or "quadrotor-figure-eight"
  ClosedLoopCase spec;
  std::unique_ptr<Predictor> predictor;
  std::unique_ptr<NewtonFlowController> controller;
  std::vector<double> times;  ///< the sample times t_j
  std::vector<Vector> states, inputs;  ///< x_j, u_j
  std::shared_ptr<const LoadedController> generated;
  std::vector<double> workspace;  ///< the generated controller's workspace (double-aligned)
  /// max_j |u_gen - u_lib|_inf / max(1, |u_lib|_inf) over the run, the generated controller
  /// fed the library's sampled states.
  double max_relative_input_difference = 0.0;
  std::size_t next = 0;  ///< the next sample a timed step takes
};

/// The paper's pendulum sine (T = 0.15, alpha = 20, preview t+T, Euler loop dt = 0.01 as the
/// sample period, Euler lookahead of 100 steps) to t_final.
inline ClosedLoopCase PendulumSineSampledCase(double t_final) {
  ClosedLoopCase spec;
  spec.label = "pendulum sine, T = 0.15, alpha = 20";
  spec.plant = std::make_shared<InvertedPendulumPlant>(1.0, 0.2);
  spec.reference = std::make_shared<SinusoidReference>(Vector::Constant(1, std::numbers::pi / 6),
                                                       Vector::Constant(1, std::numbers::pi / 8),
                                                       1.0);
  spec.predictor.horizon = 0.15;
  spec.controller.gain = GainSchedule(20.0);
  spec.simulation.t_final = t_final;
  spec.simulation.sample_period = 0.01;
  spec.simulation.output_step = 0.01;
  spec.error_window = {std::min(5.0, t_final / 2), t_final};
  return spec;
}

/// The quadrotor figure-eight of the `variants` study (QuadrotorPathCase defaults).
inline ClosedLoopCase QuadrotorFigureEightCase() {
  QuadrotorPathSettings settings;
  settings.path = QuadrotorPath::kFigureEight;
  ClosedLoopCase spec = QuadrotorPathCase(settings);
  spec.simulation.output_step = *spec.simulation.sample_period;
  return spec;
}

/// Runs spec through the library (every sample recorded), builds its controller, generates,
/// compiles and loads the generated one and compares their inputs along the run.
inline std::unique_ptr<ControllerStepCase> PrepareControllerStepCase(const std::string& name,
                                                                     const ClosedLoopCase& spec) {
  auto c = std::make_unique<ControllerStepCase>();
  c->name = name;
  c->spec = spec;
  const ClosedLoopCaseRun run = RunClosedLoopCase(spec);
  c->times.assign(run.result.time.begin(), run.result.time.end());
  for (Eigen::Index j = 0; j < run.result.states.rows(); ++j) {
    c->states.push_back(run.result.states.row(j).transpose());
    c->inputs.push_back(run.result.inputs.row(j).transpose());
  }
  c->predictor =
      std::make_unique<Predictor>(spec.model ? *spec.model : *spec.plant, spec.predictor);
  c->controller =
      std::make_unique<NewtonFlowController>(*c->predictor, *spec.reference, spec.controller);
  ControllerCodeOptions options;
  options.prefix = "performance_controller";
  c->generated = LoadedController::Load(GenerateController(spec, options), options.prefix);
  c->workspace.assign(c->generated->workspace_size() / sizeof(double) + 1, 0.0);
  Vector u = c->inputs[0];
  c->generated->Init(c->workspace.data(), u.data());
  for (std::size_t j = 0; j + 1 < c->times.size(); ++j) {
    c->generated->StepUntil(c->workspace.data(), c->times[j], c->times[j + 1],
                            c->states[j].data(), u.data());
    const Vector& expected = c->inputs[j];
    const double scale = std::max(1.0, expected.lpNorm<Eigen::Infinity>());
    c->max_relative_input_difference = std::max(
        c->max_relative_input_difference, (u - expected).lpNorm<Eigen::Infinity>() / scale);
  }
  c->generated->Init(c->workspace.data(), c->inputs[0].data());
  return c;
}

/// The library's sampled-data step at the next recorded sample: u' = InputRate(t_j, x_j, u_j).
inline void LibraryStep(ControllerStepCase& c, Vector& rate) {
  c.controller->InputRate(c.times[c.next], c.states[c.next], c.inputs[c.next], rate);
  if (++c.next + 1 >= c.times.size()) c.next = 0;
}

/// The generated step at the next recorded sample (its workspace re-initialised with u_0 when
/// the samples start over, so it follows the library's inputs).
inline int GeneratedStep(ControllerStepCase& c, double* u) {
  const std::size_t j = c.next;
  if (j == 0) c.generated->Init(c.workspace.data(), c.inputs[0].data());
  const int status =
      c.generated->StepUntil(c.workspace.data(), c.times[j], c.times[j + 1], c.states[j].data(), u);
  if (++c.next + 1 >= c.times.size()) c.next = 0;
  return status;
}

/// Latency of single generated steps, microseconds.
struct StepLatency {
  long steps = 0;
  double median_us = 0.0, p99_us = 0.0, max_us = 0.0;
};

/// Times `steps` generated steps one by one (steady_clock around each).
inline StepLatency MeasureGeneratedLatency(ControllerStepCase& c, long steps) {
  std::vector<double> micros(static_cast<std::size_t>(steps));
  std::vector<double> u(static_cast<std::size_t>(c.inputs[0].size()));
  c.next = 0;
  for (double& value : micros) {
    const auto start = std::chrono::steady_clock::now();
    GeneratedStep(c, u.data());
    const auto stop = std::chrono::steady_clock::now();
    value = std::chrono::duration<double, std::micro>(stop - start).count();
  }
  std::sort(micros.begin(), micros.end());
  StepLatency latency;
  latency.steps = steps;
  latency.median_us = micros[micros.size() / 2];
  latency.p99_us = micros[static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(steps))) - 1];
  latency.max_us = micros.back();
  return latency;
}

}  // namespace lookahead::performance
