// Platoon (paper Sec. III.C): circle geometry, a robot at rest on its reference, the discrete
// closed form of the steady state (leader and followers, both previews), the paper's
// parameters converge, seeding, the speed limit, the metrics on a hand-made run, bad input.

#include "lookahead/simulation/platoon_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "lookahead/analysis/platoon_steady_state.h"
#include "lookahead/simulation/platoon_geometry.h"
#include "lookahead/simulation/platoon_metrics.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;
using test::kPi;

PlatoonConfig WithRk4Lookahead(PlatoonConfig config) {
  config.lookahead.name = "rk4";
  config.lookahead.step_count = 100;
  return config;
}

TEST(PlatoonSteadyStateTest, FastSamplingApproachesTheContinuousLoop) {
  // As h -> 0 the loop is p'' = (alpha / T)(rho - p) - alpha p', whose response at omega is
  // 1 / (1 + i omega T - T omega^2 / alpha): the discrete H differs by O(h).
  PlatoonConfig config;
  config.controller_rate = 1e6;
  const double omega = config.leader_speed / config.circle_radius;
  const std::complex<double> continuous =
      1.0 / std::complex<double>(1.0 - config.T * omega * omega / config.alpha, omega * config.T);
  const PlatoonSteadyState steady = ComputePlatoonSteadyState(config);
  // O(h alpha) = 4.5e-5 relative at h = 1e-6 s, with a margin of 2.
  EXPECT_NEAR(steady.radius, config.circle_radius * std::abs(continuous), 1e-4 * config.circle_radius);
  // With preview t the neighbours are the chord angle plus the lag atan(omega T) (about) apart.
  config.preview = ControllerConfig::ReferencePreview::kCurrent;
  EXPECT_NEAR(ComputePlatoonSteadyState(config).angle_between,
              ChordAngle(config.circle_radius, config.spacing) - std::arg(continuous), 1e-4);
  // A platoon at rest has no error (2 R sin(asin(d / 2R)) = d up to a few ulps of d).
  config.leader_speed = 0.0;
  EXPECT_NEAR(ComputePlatoonSteadyState(config).spacing_error, 0.0, 4 * kEps);
  EXPECT_EQ(ComputePlatoonSteadyState(config).radial_error, 0.0);
}

TEST(PlatoonGeometryTest, ChordAngleAndPointBehind) {
  const double R = 0.28;
  const double d = 0.14;
  // d = 2 R sin(phi / 2): for d / (2R) = 1/4, phi = 2 asin(1/4).
  EXPECT_NEAR(ChordAngle(R, d), 2.0 * std::asin(0.25), 4 * kEps);
  EXPECT_NEAR(ChordAngle(1.0, 2.0), kPi, 4 * kEps);  // a diameter
  const Eigen::Vector2d center(0.1, -0.2);
  const Eigen::Vector2d on_circle = CirclePoint(center, R, 0.7);
  const Eigen::Vector2d behind = PointOnCircleBehind(center, R, on_circle, d);
  // On the circle, at chord distance d, clockwise (negative cross product about C).
  // Tolerances: a few ulps of the 0.3-sized coordinates through sin, cos and atan2.
  EXPECT_NEAR((behind - center).norm(), R, 8 * kEps);
  EXPECT_NEAR((behind - on_circle).norm(), d, 8 * kEps);
  const Eigen::Vector2d a = on_circle - center;
  const Eigen::Vector2d b = behind - center;
  EXPECT_LT(a.x() * b.y() - a.y() * b.x(), 0.0);
  // An off-circle point is projected first: the same result from any point on the ray.
  const Eigen::Vector2d outside = center + 1.7 * (on_circle - center);
  EXPECT_NEAR((PointOnCircleBehind(center, R, outside, d) - behind).norm(), 0.0, 8 * kEps);
}

TEST(PlatoonGeometryTest, ProjectionOntoCircle) {
  const Eigen::Vector2d center(1.0, 2.0);
  const Eigen::Vector2d projected = ProjectOntoCircle(center, 0.5, Eigen::Vector2d(4.0, 6.0));
  // (3, 4) / 5 scaled to 0.5: (0.3, 0.4) from the centre.
  EXPECT_NEAR(projected.x(), 1.3, 4 * kEps);
  EXPECT_NEAR(projected.y(), 2.4, 4 * kEps);
  // The centre itself projects to C + R (1, 0) by convention.
  EXPECT_EQ(ProjectOntoCircle(center, 0.5, center), Eigen::Vector2d(1.5, 2.0));
  EXPECT_THROW(ProjectOntoCircle(center, 0.0, center), std::invalid_argument);
  EXPECT_THROW(ChordAngle(0.28, 0.57), std::invalid_argument);
  EXPECT_THROW(ChordAngle(0.28, 0.0), std::invalid_argument);
}

TEST(PlatoonSimulatorTest, RobotOnItsReferenceAtRestStaysThere) {
  PlatoonConfig config;
  config.robot_count = 1;
  config.leader_speed = 0.0;
  config.position_offset_stddev = 0.0;
  config.heading_stddev = 0.0;
  config.t_final = 2.0;
  const PlatoonResult result = SimulatePlatoon(config);
  ASSERT_FALSE(result.diverged) << result.divergence_reason;
  ASSERT_EQ(result.sample_count(), 61u);  // 2 s at 30 Hz and t = 0
  // r - g(0) = 0 at rest exactly on the reference: u' = 0, nothing moves (exact zero rates;
  // the only rounding is in placing the body l behind the point: a few ulps of R).
  for (std::size_t j = 0; j < result.sample_count(); ++j) {
    EXPECT_NEAR((result.Point(j, 0) - Eigen::Vector2d(0.28, 0.0)).norm(), 0.0, 8 * kEps);
    EXPECT_EQ(result.Input(j, 0), Eigen::Vector2d::Zero());
  }
}

// The run's end as a value, as a tracking run gives it: completed, diverged at the divergence
// bound (every state of a robot 0.28 m from the centre exceeds 1 mm), and a failed CVODES
// solve of the plant allowed one internal step per sample (CV_TOO_MUCH_WORK).
TEST(PlatoonSimulatorTest, TheStatusTellsADivergenceFromAFailedSolve) {
  PlatoonConfig config;
  config.robot_count = 2;
  config.t_final = 0.5;
  EXPECT_EQ(SimulatePlatoon(config).status, RunStatus::kCompleted);
  PlatoonConfig bounded = config;
  bounded.divergence_bound = 1e-3;
  const PlatoonResult diverged = SimulatePlatoon(bounded);
  EXPECT_TRUE(diverged.diverged);
  EXPECT_EQ(diverged.status, RunStatus::kDiverged) << diverged.divergence_reason;
  PlatoonConfig failing = config;
  failing.loop = IntegratorConfig{};
  failing.loop.name = "cvodes-bdf";
  failing.loop.max_steps = 1;
  const PlatoonResult failed = SimulatePlatoon(failing);
  EXPECT_TRUE(failed.diverged);
  EXPECT_EQ(failed.status, RunStatus::kSolverFailure) << failed.divergence_reason;
  EXPECT_NE(failed.divergence_reason.find("CV_TOO_MUCH_WORK"), std::string::npos)
      << failed.divergence_reason;
}

TEST(PlatoonSimulatorTest, LeaderSteadyStateMatchesDiscreteClosedForm) {
  PlatoonConfig config = WithRk4Lookahead(PlatoonConfig{});
  config.robot_count = 1;
  for (const auto preview :
       {ControllerConfig::ReferencePreview::kAhead, ControllerConfig::ReferencePreview::kCurrent}) {
    config.preview = preview;
    const PlatoonResult result = SimulatePlatoon(config);
    ASSERT_FALSE(result.diverged) << result.divergence_reason;
    const PlatoonMetrics m = ComputePlatoonMetrics(result, config, {15.0, 20.0});
    const PlatoonSteadyState steady = ComputePlatoonSteadyState(config);
    // The slow discrete pole 0.942 per sample leaves ~1e-12 of the cm-sized start by t = 15;
    // rk4 lookahead and loop errors are ~1e-12 m: 1e-10 m is far above both.
    EXPECT_NEAR(m.radial_error_max, std::abs(steady.radial_error), 1e-10);
    EXPECT_NEAR(m.leader_mean_speed, steady.leader_chord_speed, 1e-10);
    // The leader sits at the closed form's phase behind its circle point r_1(t): the chord
    // |p - r_1| of the two radii R |H| and R at that angle.
    const double lag = std::abs(std::polar(steady.radius, steady.leader_phase) - config.circle_radius);
    EXPECT_NEAR(m.leader_position_error_max, lag, 1e-10);
  }
}

TEST(PlatoonSimulatorTest, PaperPlatoonConvergesToClosedFormSpacing) {
  // The paper's settings: 8 robots, T = 0.6, alpha = 45, 30 Hz, Euler lookahead (100 steps).
  for (const auto preview :
       {ControllerConfig::ReferencePreview::kAhead, ControllerConfig::ReferencePreview::kCurrent}) {
    PlatoonConfig config;
    config.preview = preview;
    const PlatoonResult result = SimulatePlatoon(config);
    ASSERT_FALSE(result.diverged) << result.divergence_reason;
    const PlatoonMetrics m = ComputePlatoonMetrics(result, config, {15.0, 20.0});
    const PlatoonSteadyState steady = ComputePlatoonSteadyState(config);
    // Transient of the 7-robot chain at t = 15: ~(1.8 t)^6 / 6! e^{-1.8 t} ~ 1e-6 of the
    // cm-sized start, i.e. ~1e-8 m; the Euler lookahead's error in g and dg/du (step 0.006 s,
    // turn rate ~0.2 rad/s in steady state) is below 1e-7 m. Bound: 1e-6 m.
    EXPECT_NEAR(m.spacing_error_max, std::abs(steady.spacing_error), 1e-6);
    EXPECT_NEAR(m.radial_error_max, std::abs(steady.radial_error), 1e-6);
    EXPECT_GT(m.min_pair_distance, 0.03);  // no collision of the 3 cm robots
    if (preview == ControllerConfig::ReferencePreview::kAhead) {
      // The paper's claim: the spacing converges to 14 cm (here to well within 1 mm).
      EXPECT_LT(m.spacing_error_max, 1e-3);
    } else {
      // Without preview each follower lags its target by about T v = 3 cm of arc.
      EXPECT_GT(m.spacing_error_max, 0.02);
    }
  }
}

TEST(PlatoonSimulatorTest, SeededRunsAreReproducibleAndDifferAcrossSeeds) {
  PlatoonConfig config;
  config.robot_count = 4;
  config.t_final = 3.0;
  const PlatoonResult first = SimulatePlatoon(config);
  const PlatoonResult again = SimulatePlatoon(config);
  EXPECT_EQ(first.points, again.points);  // bit for bit: same seed, same arithmetic
  EXPECT_EQ(PlatoonInitialStates(config), PlatoonInitialStates(config));
  config.seed = 2;
  const PlatoonResult other = SimulatePlatoon(config);
  EXPECT_GT((first.points.row(0) - other.points.row(0)).norm(), 1e-4);  // offsets ~1 cm
  // The initial spread follows the configured deviations: offsets of the points from their
  // nominal places over many robots have a sample deviation near 1 cm (64 robots x 2
  // coordinates: the relative standard error is 1 / sqrt(2 * 128) ~ 6%; 25% is 4 of them).
  config.robot_count = 64;
  config.spacing = 0.0274;  // 64 chords of the circle fit
  const Vector states = PlatoonInitialStates(config);
  const double behind = ChordAngle(config.circle_radius, config.spacing);
  double sum_squares = 0.0;
  for (int i = 0; i < 64; ++i) {
    const double theta = states[3 * i + 2];
    const Eigen::Vector2d point(states[3 * i] + 0.03 * std::cos(theta),
                                states[3 * i + 1] + 0.03 * std::sin(theta));
    sum_squares += (point - CirclePoint(config.circle_center, config.circle_radius, -i * behind))
                       .squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum_squares / 128.0), 0.01, 0.0025);
}

TEST(PlatoonSimulatorTest, SpeedLimitCapsTheBodySpeed) {
  PlatoonConfig config;
  config.robot_count = 3;
  config.t_final = 5.0;
  config.speed_limit = 0.04;  // below the leader's 5 cm/s: the cap binds
  const PlatoonResult result = SimulatePlatoon(config);
  ASSERT_FALSE(result.diverged) << result.divergence_reason;
  const double h = config.sample_period();
  double fastest = 0.0;
  for (std::size_t j = 1; j < result.sample_count(); ++j) {
    for (int i = 0; i < 3; ++i) {
      const auto row = static_cast<Eigen::Index>(j);
      const Eigen::Vector2d step = result.states.block<1, 2>(row, 3 * i).transpose() -
                                   result.states.block<1, 2>(row - 1, 3 * i).transpose();
      fastest = std::max(fastest, step.norm() / h);
    }
  }
  // A chord of the body's path is never longer than the arc, at most v_max h (rk4's error on
  // the 3.3 ms steps is ~1e-12 m per sample: 1e-9 relative is ample).
  EXPECT_LE(fastest, config.speed_limit * (1.0 + 1e-9));
  EXPECT_GT(fastest, 0.9 * config.speed_limit);  // and it is reached
}

TEST(PlatoonMetricsTest, HandMadeRun) {
  PlatoonConfig config;
  config.robot_count = 2;
  PlatoonResult result;
  result.robot_count = 2;
  result.t_final = 2.0;
  result.time = {0.0, 1.0, 2.0};
  result.points.resize(3, 4);
  // Leader at (0.28, 0), (0.28, 0.03), (0.28, 0.07): 0.04 m over the window [1, 2]; the
  // follower 0.18, 0.13, 0.14 behind it along x (the 0.18 at t = 0 is outside the window).
  result.points << 0.28, 0.0, 0.10, 0.0,  //
      0.28, 0.03, 0.15, 0.03,             //
      0.28, 0.07, 0.14, 0.07;
  result.inputs = Matrix::Zero(3, 4);
  result.inputs(1, 2) = -0.5;
  result.input_rates = Matrix::Constant(3, 4, std::numeric_limits<double>::quiet_NaN());
  result.input_rates(0, 1) = 2.0;
  result.leader_targets.resize(3, 2);
  result.leader_targets << 0.28, 0.0, 0.28, 0.0, 0.28, 0.0;
  result.pair_distances.resize(3, 1);
  result.radial_errors.resize(3, 2);
  for (Eigen::Index j = 0; j < 3; ++j) {
    result.pair_distances(j, 0) = (result.Point(j, 1) - result.Point(j, 0)).norm();
    for (int i = 0; i < 2; ++i) {
      result.radial_errors(j, i) = result.Point(j, i).norm() - 0.28;
    }
  }
  const PlatoonMetrics m = ComputePlatoonMetrics(result, config, {1.0, 2.0});
  // Tolerances: a few ulps of the 0.3-sized coordinates.
  EXPECT_NEAR(m.spacing_error_max, 0.01, 8 * kEps);  // 0.13 at t = 1 (0.18 at t = 0 excluded)
  EXPECT_NEAR(m.leader_mean_speed, 0.04, 8 * kEps);
  EXPECT_NEAR(m.leader_speed_error, 0.01, 8 * kEps);
  EXPECT_NEAR(m.leader_position_error_max, 0.07, 8 * kEps);
  // The follower, deep inside the circle, at t = 1: |(0.15, 0.03)| - 0.28.
  EXPECT_NEAR(m.radial_error_max, 0.28 - std::hypot(0.15, 0.03), 8 * kEps);
  EXPECT_NEAR(m.min_pair_distance, 0.13, 8 * kEps);
  EXPECT_EQ(m.peak_abs_input, 0.5);
  EXPECT_EQ(m.peak_abs_input_rate, 2.0);
  EXPECT_THROW(ComputePlatoonMetrics(result, config, {1.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(ComputePlatoonMetrics(result, config, {1.0, 1.0}), std::invalid_argument);
  // A run that stopped early has no converged values.
  result.diverged = true;
  EXPECT_TRUE(std::isinf(ComputePlatoonMetrics(result, config, {1.0, 2.0}).spacing_error_max));
}

TEST(PlatoonConfigTest, BadConfigsAreRejected) {
  const auto expect_invalid = [](auto edit, const char* field) {
    PlatoonConfig config;
    edit(config);
    try {
      SimulatePlatoon(config);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  };
  expect_invalid([](PlatoonConfig& c) { c.robot_count = 0; }, "robot_count");
  expect_invalid([](PlatoonConfig& c) { c.circle_radius = 0.0; }, "circle_radius");
  expect_invalid([](PlatoonConfig& c) { c.circle_radius = -1.0; }, "circle_radius");
  expect_invalid([](PlatoonConfig& c) { c.spacing = 0.56; }, "spacing");  // = 2R
  expect_invalid([](PlatoonConfig& c) { c.spacing = 0.0; }, "spacing");
  expect_invalid([](PlatoonConfig& c) { c.controller_rate = 0.0; }, "controller_rate");
  // A sample period longer than the run (--dt 1e12 ran at 1e-12 Hz), or more samples than a
  // run records.
  expect_invalid([](PlatoonConfig& c) { c.controller_rate = 1e-12; }, "controller_rate = 1e-12");
  expect_invalid([](PlatoonConfig& c) { c.controller_rate = 1e12; }, "controller_rate = 1e+12");
  expect_invalid([](PlatoonConfig& c) { c.T = -0.6; }, "T");
  expect_invalid([](PlatoonConfig& c) { c.alpha = std::nan(""); }, "alpha");
  expect_invalid([](PlatoonConfig& c) { c.speed_limit = 0.0; }, "speed_limit");
  expect_invalid([](PlatoonConfig& c) { c.heading_stddev = -1.0; }, "heading_stddev");
  expect_invalid([](PlatoonConfig& c) { c.loop.name = "leapfrog"; }, "leapfrog");
  PlatoonConfig config;
  EXPECT_THROW(SimulatePlatoon(config, Vector::Zero(5)), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
