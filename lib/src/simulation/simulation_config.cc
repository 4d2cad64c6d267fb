#include "lookahead/simulation/simulation_config.h"

#include <cmath>
#include <algorithm>
#include <limits>
#include <optional>
#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr const char* kSimulationConfigContext = "SimulationConfig";

// The step size a fixed-step loop takes (nullopt for a step count or an adaptive loop).
std::optional<double> LoopStepSize(const IntegratorConfig& loop) {
  if (!IsFixedStepIntegratorName(loop.name)) return std::nullopt;
  if (loop.step_size) return loop.step_size;
  if (loop.step_count) return std::nullopt;
  return kDefaultLoopStep;
}

// Loop steps of size h in an interval (the rounding rule of FixedStepGrid, without its
// int64 conversion so that absurd quotients are reported, not wrapped).
double StepsIn(double interval, double h) {
  const double quotient = interval / h;
  const double nearest = std::round(quotient);
  const double slack = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, quotient);
  return std::abs(quotient - nearest) <= slack ? nearest : std::ceil(quotient);
}

void RequireLoopStepsPerInterval(double steps, double h, const char* interval_name,
                                 double interval) {
  if (steps > kMaxLoopStepsPerInterval) {
    ThrowInvalidArgument(kSimulationConfigContext, "loop.step_size", FormatNumber(h),
                         "at most " + FormatNumber(kMaxLoopStepsPerInterval) + " steps per " +
                             interval_name + " = " + FormatNumber(interval) + " (it would take " +
                             FormatNumber(steps) + ")");
  }
}

}  // namespace

void ValidateSimulationConfig(const SimulationConfig& config) {
  RequireFinite(kSimulationConfigContext, "t_initial", config.t_initial);
  RequireFinite(kSimulationConfigContext, "t_final", config.t_final);
  if (!(config.t_final > config.t_initial)) {
    ThrowInvalidArgument(kSimulationConfigContext, "t_final", FormatNumber(config.t_final),
                         "> t_initial = " + FormatNumber(config.t_initial));
  }
  RequirePositive(kSimulationConfigContext, "output_step", config.output_step);
  ValidateIntegratorConfig(config.loop);
  if (config.sample_period) {
    const double h = *config.sample_period;
    RequirePositive(kSimulationConfigContext, "sample_period", h);
    // output_step = m h for an integer m >= 1, up to the rounding of the quotient (64 eps, the
    // slack FixedStepGrid allows).
    const double quotient = config.output_step / h;
    const double nearest = std::round(quotient);
    if (nearest < 1.0 ||
        std::abs(quotient - nearest) > 64.0 * std::numeric_limits<double>::epsilon() * quotient) {
      ThrowInvalidArgument(kSimulationConfigContext, "output_step",
                           FormatNumber(config.output_step),
                           "an integer multiple of sample_period = " + FormatNumber(h));
    }
  }
  if (!(config.divergence_bound > 0.0)) {
    ThrowInvalidArgument(kSimulationConfigContext, "divergence_bound",
                         FormatNumber(config.divergence_bound), "> 0");
  }
  ValidateMeasurementNoise(kSimulationConfigContext, config.measurement_noise);
  if (config.input_delay_samples < 0 || config.input_delay_samples > kMaxInputDelaySamples) {
    ThrowInvalidArgument(kSimulationConfigContext, "input_delay_samples",
                         std::to_string(config.input_delay_samples),
                         ">= 0 and <= " + std::to_string(kMaxInputDelaySamples));
  }
  if (!config.sample_period && config.measurement_noise.enabled()) {
    ThrowInvalidArgument(kSimulationConfigContext, "measurement_noise.standard_deviation",
                         FormatNumber(config.measurement_noise.standard_deviation),
                         "0 unless sample_period is set (noise is on the sampled state)");
  }
  if (!config.sample_period && config.input_delay_samples != 0) {
    ThrowInvalidArgument(kSimulationConfigContext, "input_delay_samples",
                         std::to_string(config.input_delay_samples),
                         "0 unless sample_period is set (the delay counts sample periods)");
  }
  const double run_length = config.t_final - config.t_initial;
  const std::optional<double> h = LoopStepSize(config.loop);
  // A step longer than the run would silently become one step of the run's length.
  if (h && *h > run_length) {
    ThrowInvalidArgument(kSimulationConfigContext, "loop.step_size", FormatNumber(*h),
                         "<= t_final - t_initial = " + FormatNumber(run_length));
  }
  if (config.sample_period && *config.sample_period > run_length) {
    ThrowInvalidArgument(kSimulationConfigContext, "sample_period",
                         FormatNumber(*config.sample_period),
                         "<= t_final - t_initial = " + FormatNumber(run_length));
  }
  if (h) {
    const double interval = config.sample_period ? *config.sample_period : config.output_step;
    const double steps = config.sample_period ? StepsIn(interval, *h)
                                              : std::max(1.0, std::round(interval / *h));
    RequireLoopStepsPerInterval(steps, *h,
                                config.sample_period ? "sample_period" : "output_step", interval);
  }
  const double samples = (config.t_final - config.t_initial) / config.output_step;
  if (samples > kMaxRecordedSamples) {
    ThrowInvalidArgument(kSimulationConfigContext, "output_step", FormatNumber(config.output_step),
                         "at most " + FormatNumber(kMaxRecordedSamples) + " samples over [" +
                             FormatNumber(config.t_initial) + ", " + FormatNumber(config.t_final) +
                             "] (it would record " + FormatNumber(samples) + ")");
  }
}

SimulationConfig ResolveSimulationConfig(const SimulationConfig& config) {
  ValidateSimulationConfig(config);
  SimulationConfig resolved = config;
  const std::optional<double> h = LoopStepSize(config.loop);
  if (!h) return resolved;
  resolved.loop.step_size = *h;
  if (config.sample_period) return resolved;
  const double quotient = config.output_step / *h;
  const double nearest = std::round(quotient);
  const double slack = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, quotient);
  if (nearest >= 1.0 && std::abs(quotient - nearest) <= slack) return resolved;
  resolved.output_step = std::max(1.0, nearest) * *h;
  ValidateSimulationConfig(resolved);
  return resolved;
}

}  // namespace lookahead
