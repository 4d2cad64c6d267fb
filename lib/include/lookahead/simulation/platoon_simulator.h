#pragma once
/// @file
/// The simulated robot platoon of paper Sec. III.C: N unicycles, each steered through a point
/// ahead of it by its own lookahead Newton-flow controller in sampled-data form.

#include <vector>

#include <Eigen/Dense>

#include "lookahead/core/types.h"
#include "lookahead/simulation/platoon_config.h"
#include "lookahead/simulation/platoon_result.h"

namespace lookahead {

/// The initial states (px, py, theta) of the robots, stacked (3N): robot i's steered point is
/// placed at its nominal place on the circle, C + R (cos phi_i, sin phi_i) with
/// phi_i = leader_initial_angle - i 2 asin(d / (2R)) (i = 0 the leader), plus an offset with
/// independent N(0, position_offset_stddev^2) coordinates; its heading is the counter-clockwise
/// tangent phi_i + pi / 2 plus N(0, heading_stddev^2); the body sits l behind the point.
/// The normal deviates come from std::mt19937_64 seeded with config.seed through Box-Muller on
/// 53-bit uniforms (no std::normal_distribution, whose algorithm varies across libraries), in
/// the order: robot 0 (dx, dy, dtheta), robot 1, ...
/// @throws std::invalid_argument as ValidatePlatoonConfig.
Vector PlatoonInitialStates(const PlatoonConfig& config);

/// The leader's circle point at time t: C + R (cos(phi0 + v t / R), sin(phi0 + v t / R)).
Eigen::Vector2d LeaderReferencePoint(const PlatoonConfig& config, double t);

/// Runs the platoon from `initial_states` (3N; PlatoonInitialStates(config) when empty), all
/// inputs zero at t = 0 (robots at rest).
///
/// At each sample t_j = j h (h = 1 / controller_rate, the last interval shortened to land on
/// t_final), from the states at t_j:
///  - references: leader r_1 = LeaderReferencePoint(t_j + T) (preview t+T) or (t_j) (preview
///    t); follower i: PointOnCircleBehind(C, R, q_{i-1}, d) with q_{i-1} = p_{i-1} + T u_{i-1}
///    (the predecessor's predicted point, exact for p' = u without speed limit) or p_{i-1};
///  - every robot: u_i' = alpha (dg_i/du)^{-1} (r_i - g_i(u_i)) by its own predictor (of the
///    uncapped unicycle; the speed limit acts only in the simulated robots);
///  - then each plant is advanced over [t_j, t_{j+1}] by the loop integrator with u_i held, and
///    u_i <- u_i + (t_{j+1} - t_j) u_i'.
/// Every sample is recorded (including the last, at t_final, with its rates). A robot state
/// beyond divergence_bound, a non-finite state, a SolverError or a SingularJacobianError stops
/// the run as diverged (not rethrown).
/// @throws std::invalid_argument as ValidatePlatoonConfig, or initial_states of a size other
///   than 3N or not finite.
PlatoonResult SimulatePlatoon(const PlatoonConfig& config, const VectorConstRef& initial_states);
/// SimulatePlatoon(config, PlatoonInitialStates(config)).
PlatoonResult SimulatePlatoon(const PlatoonConfig& config);

}  // namespace lookahead
