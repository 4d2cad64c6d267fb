#include "lookahead/simulation/platoon_config.h"

#include <cmath>
#include <string>

#include "lookahead/core/validation.h"
#include "lookahead/simulation/simulation_config.h"

namespace lookahead {

IntegratorConfig PlatoonConfig::PaperPlatoonLookaheadConfig() {
  IntegratorConfig config;
  config.name = "euler";
  config.step_count = 100;
  return config;
}

IntegratorConfig PlatoonConfig::DefaultPlatoonLoopConfig() {
  IntegratorConfig config;
  config.name = "rk4";
  config.step_count = 10;
  return config;
}

void ValidatePlatoonConfig(const PlatoonConfig& config) {
  constexpr const char* kContext = "PlatoonConfig";
  if (config.robot_count < 1) {
    ThrowInvalidArgument(kContext, "robot_count", std::to_string(config.robot_count), ">= 1");
  }
  RequireFinite(kContext, "circle_center", Matrix(config.circle_center));
  RequirePositive(kContext, "circle_radius", config.circle_radius);
  RequirePositive(kContext, "spacing", config.spacing);
  if (!(config.spacing < 2.0 * config.circle_radius)) {
    ThrowInvalidArgument(kContext, "spacing", FormatNumber(config.spacing),
                         "< 2 circle_radius = " + FormatNumber(2.0 * config.circle_radius) +
                             " (a chord of the circle)");
  }
  RequirePositive(kContext, "lookahead_distance", config.lookahead_distance);
  RequireFinite(kContext, "leader_speed", config.leader_speed);
  RequireFinite(kContext, "leader_initial_angle", config.leader_initial_angle);
  RequirePositive(kContext, "T", config.T);
  RequirePositive(kContext, "alpha", config.alpha);
  RequirePositive(kContext, "controller_rate", config.controller_rate);
  RequirePositive(kContext, "t_final", config.t_final);
  // One sample period at least, and no more samples than a run records (kMaxRecordedSamples).
  if (!(config.sample_period() <= config.t_final)) {
    ThrowInvalidArgument(kContext, "controller_rate", FormatNumber(config.controller_rate),
                         ">= 1 / t_final = " + FormatNumber(1.0 / config.t_final) +
                             " (a sample period of " + FormatNumber(config.sample_period()) +
                             " s is longer than the run)");
  }
  if (!(config.t_final * config.controller_rate <= kMaxRecordedSamples)) {
    ThrowInvalidArgument(kContext, "controller_rate", FormatNumber(config.controller_rate),
                         "<= " + FormatNumber(kMaxRecordedSamples / config.t_final) +
                             " (at most " + FormatNumber(kMaxRecordedSamples) +
                             " samples in the run)");
  }
  if (!(config.speed_limit > 0.0)) {
    ThrowInvalidArgument(kContext, "speed_limit", FormatNumber(config.speed_limit),
                         "> 0 (or +infinity for none)");
  }
  RequireNonNegative(kContext, "position_offset_stddev", config.position_offset_stddev);
  RequireNonNegative(kContext, "heading_stddev", config.heading_stddev);
  RequirePositive(kContext, "divergence_bound", config.divergence_bound);
  ValidateIntegratorConfig(config.lookahead);
  ValidateIntegratorConfig(config.loop);
}

}  // namespace lookahead
