#pragma once
/// @file
/// Settings of the simulated robot platoon (paper Sec. III.C, Figs. 6-7).

#include <cstdint>
#include <limits>

#include <Eigen/Dense>

#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/integrators/integrator_config.h"

namespace lookahead {

/// A platoon of unicycle robots on a reference circle B(C, R). Robot 1 (the leader) tracks a
/// point moving counter-clockwise on the circle at leader_speed; robot i > 1 tracks the point
/// on the circle at chord distance `spacing` behind robot i - 1. Each robot is a
/// UnicyclePointAheadPlant steered through the point lookahead_distance ahead of it, with its
/// own lookahead Predictor and Newton-flow controller u' = alpha (dg/du)^{-1} (r_i - g_i(u))
/// evaluated in sampled-data form at controller_rate. Defaults are the paper's experiment.
struct PlatoonConfig {
  int robot_count = 8;                               ///< N >= 1
  Eigen::Vector2d circle_center = Eigen::Vector2d::Zero();  ///< C in metres
  double circle_radius = 0.28;                        ///< R > 0 in metres
  double spacing = 0.14;                              ///< chord distance d, 0 < d < 2R, metres
  double lookahead_distance = 0.03;                   ///< l > 0: the steered point, metres
  /// Speed of the leader's reference point along the circle in m/s: > 0 counter-clockwise,
  /// < 0 clockwise (finite).
  double leader_speed = 0.05;
  /// Polar angle (rad) of the leader's reference at t = 0; robot i starts nominally at
  /// leader_initial_angle - (i - 1) * 2 asin(d / (2R)).
  double leader_initial_angle = 0.0;
  double T = 0.6;                                     ///< lookahead horizon in seconds, > 0
  double alpha = 45.0;                                ///< controller gain, > 0
  double controller_rate = 30.0;                      ///< samples per second, > 0
  double t_final = 20.0;                              ///< seconds, > 0
  /// kAhead ("t+T", default): references at t + T: the leader's circle point at t + T, a
  /// follower's from its predecessor's predicted point p + T u. kCurrent ("t"): the leader's
  /// point at t, a follower's from its predecessor's current point.
  ControllerConfig::ReferencePreview preview = ControllerConfig::ReferencePreview::kAhead;
  /// The lookahead integrator of every robot's predictor (paper: forward Euler, 100 steps).
  IntegratorConfig lookahead = PaperPlatoonLookaheadConfig();
  /// The integrator of each robot's plant between samples, input held (default rk4 with 10
  /// steps per sample: the unicycle turns at most |u| / l ~ a few rad/s, so a step of 3.3 ms
  /// leaves a local error far below a micrometre, and the plant is simulated, not modelled).
  IntegratorConfig loop = DefaultPlatoonLoopConfig();
  /// Linear speed cap of every robot (m/s; the testbed caps about 0.2); +infinity for none.
  /// It acts in the robots (actuator saturation); the predictors use the uncapped model, as
  /// a capped lookahead makes dg/du singular whenever the cap binds over the whole horizon.
  double speed_limit = std::numeric_limits<double>::infinity();
  std::uint64_t seed = 1;                             ///< of the initial perturbations
  /// Standard deviation (m) of the seeded offset of each coordinate of each robot's steered
  /// point from its nominal place on the circle; >= 0.
  double position_offset_stddev = 0.01;
  /// Standard deviation (rad) of the seeded heading offset from the counter-clockwise tangent;
  /// >= 0 (default 20 degrees).
  double heading_stddev = 20.0 * 3.14159265358979323846 / 180.0;
  /// A robot state with |x|_inf above this (metres, or a non-finite entry) stops the run as
  /// diverged; > 0.
  double divergence_bound = 1e3;

  /// The sample period 1 / controller_rate.
  double sample_period() const { return 1.0 / controller_rate; }

  /// Forward Euler with 100 steps per lookahead (step 0.01 T), as in the paper.
  static IntegratorConfig PaperPlatoonLookaheadConfig();
  /// rk4 with 10 steps per sample interval.
  static IntegratorConfig DefaultPlatoonLoopConfig();
};

/// Checks every field; @throws std::invalid_argument naming the field and its value
/// (robot_count < 1, radius <= 0, spacing <= 0 or >= 2R, controller_rate <= 0, a sample period
/// longer than t_final or more than kMaxRecordedSamples samples, ...).
void ValidatePlatoonConfig(const PlatoonConfig& config);

}  // namespace lookahead
