#include "lookahead/systems/unicycle_point_ahead_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/systems/finite_difference_jacobian.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;
using test::kInfinity;
using test::kPi;

constexpr unsigned kSeed = 20240611;
constexpr int kSamples = 500;

// Random (px, py, theta) with theta over two turns either way, and u = (ux, uy) in a box.
class RandomPoints {
 public:
  explicit RandomPoints(unsigned seed) : generator_(seed) {}
  Vector State() {
    std::uniform_real_distribution<double> position(-5.0, 5.0);
    std::uniform_real_distribution<double> heading(-2 * kPi, 2 * kPi);
    const double px = position(generator_);
    const double py = position(generator_);
    return Vector{{px, py, heading(generator_)}};
  }
  Vector Input(double magnitude) {
    std::uniform_real_distribution<double> component(-magnitude, magnitude);
    const double ux = component(generator_);
    return Vector{{ux, component(generator_)}};
  }

 private:
  std::mt19937 generator_;
};

// dp/dt = dh/dx f(x, u) for the plant's own output map.
Vector PointVelocity(const UnicyclePointAheadPlant& plant, const Vector& x, const Vector& u) {
  Vector xdot(3);
  plant.Dynamics(0.0, x, u, xdot);
  Matrix dhdx(2, 3);
  plant.OutputJacobian(x, dhdx);
  return dhdx * xdot;
}

TEST(UnicyclePointAheadPlantTest, DimensionsAndDefaults) {
  const UnicyclePointAheadPlant plant;
  EXPECT_EQ(plant.name(), "unicycle-point-ahead");
  EXPECT_EQ(plant.state_dimension(), 3);
  EXPECT_EQ(plant.input_dimension(), 2);
  EXPECT_EQ(plant.output_dimension(), 2);
  EXPECT_EQ(plant.lookahead_distance(), 0.03);
  EXPECT_EQ(plant.speed_limit(), kInfinity);
  EXPECT_TRUE(plant.has_analytic_jacobians());
  EXPECT_TRUE(plant.has_analytic_output_jacobian());
}

TEST(UnicyclePointAheadPlantTest, OutputIsThePointAhead) {
  const UnicyclePointAheadPlant plant(0.5);
  Vector y(2);
  plant.Output(Vector{{1.0, 2.0, kPi / 2}}, y);  // facing +y: the point is 0.5 above
  EXPECT_NEAR(y[0], 1.0, 4 * kEps);              // cos(pi/2) ~ 6e-17 times 0.5
  EXPECT_NEAR(y[1], 2.5, 4 * kEps);
  plant.Output(Vector{{-1.0, 0.0, kPi}}, y);  // facing -x
  EXPECT_NEAR(y[0], -1.5, 4 * kEps);
  EXPECT_NEAR(y[1], 0.0, 4 * kEps);
}

TEST(UnicyclePointAheadPlantTest, UnicycleKinematicsAtAKnownState) {
  // Facing +x (theta = 0) with u = (0.4, 0.06) and l = 0.03: v = ux = 0.4,
  // omega = uy / l = 2, so x' = (0.4, 0, 2).
  const UnicyclePointAheadPlant plant(0.03);
  Vector xdot(3);
  plant.Dynamics(0.0, Vector{{3.0, -1.0, 0.0}}, Vector{{0.4, 0.06}}, xdot);
  EXPECT_EQ(xdot[0], 0.4);
  EXPECT_EQ(xdot[1], 0.0);
  EXPECT_NEAR(xdot[2], 2.0, 2 * kEps * 2.0);  // 0.06 / 0.03 rounds twice
}

TEST(UnicyclePointAheadPlantTest, PointAheadMovesWithTheCommandedVelocity) {
  // The whole point of the mapping: p' = dh/dx f(x, u) = u, for every state and input.
  RandomPoints points(kSeed);
  for (const double l : {0.03, 0.5, 2.0}) {
    const UnicyclePointAheadPlant plant(l);
    for (int sample = 0; sample < kSamples; ++sample) {
      const Vector x = points.State();
      const Vector u = points.Input(2.0);
      const Vector velocity = PointVelocity(plant, x, u);
      // Each component is a sum of products c^2 ux + s c uy + s^2 ux - s c uy, with a division
      // and multiplication by l in between: a few roundings of |u|_1 <= 4. 16 eps of |u|_1.
      const double tolerance = 16 * kEps * std::max(1.0, u.lpNorm<1>());
      EXPECT_NEAR(velocity[0], u[0], tolerance) << "x = " << x.transpose() << ", l = " << l;
      EXPECT_NEAR(velocity[1], u[1], tolerance) << "x = " << x.transpose() << ", l = " << l;
    }
  }
}

TEST(UnicyclePointAheadPlantTest, SpeedLimitBoundsTheForwardSpeed) {
  const double v_max = 0.5;
  const UnicyclePointAheadPlant limited(0.03, v_max);
  const UnicyclePointAheadPlant unlimited(0.03);
  EXPECT_EQ(limited.speed_limit(), v_max);
  RandomPoints points(kSeed + 1);
  int clipped_samples = 0;
  int free_samples = 0;
  for (int sample = 0; sample < kSamples; ++sample) {
    const Vector x = points.State();
    const Vector u = points.Input(1.5);
    Vector xdot(3);
    limited.Dynamics(0.0, x, u, xdot);
    // |(px', py')| = |v|, the forward speed; one rounding in each product and the hypot.
    const double speed = std::hypot(xdot[0], xdot[1]);
    EXPECT_LE(speed, v_max * (1 + 4 * kEps)) << "u = " << u.transpose();

    const double raw_speed = std::cos(x[2]) * u[0] + std::sin(x[2]) * u[1];
    Vector free_xdot(3);
    unlimited.Dynamics(0.0, x, u, free_xdot);
    // The turn rate is never clipped.
    EXPECT_EQ(xdot[2], free_xdot[2]);
    if (std::abs(raw_speed) < v_max * (1 - 1e-9)) {
      ++free_samples;
      // Inside the limit nothing changes, so p' = u still holds.
      EXPECT_EQ(xdot, free_xdot);
    } else if (std::abs(raw_speed) > v_max * (1 + 1e-9)) {
      ++clipped_samples;
      // Beyond it the robot drives at the limit in the commanded direction (signed speed).
      const double signed_speed = std::cos(x[2]) * xdot[0] + std::sin(x[2]) * xdot[1];
      EXPECT_NEAR(signed_speed, std::copysign(v_max, raw_speed), 4 * kEps * v_max);
    }
  }
  // Both regimes were exercised (|u| up to 2.1 against v_max = 0.5).
  EXPECT_GT(clipped_samples, kSamples / 10);
  EXPECT_GT(free_samples, kSamples / 10);
}

// Compares the plant's analytic Jacobians with central differences of its own Dynamics/Output.
void ExpectJacobiansMatchFiniteDifferences(const UnicyclePointAheadPlant& plant, const Vector& x,
                                           const Vector& u) {
  Matrix dfdx(3, 3);
  Matrix dfdu(3, 2);
  plant.DynamicsJacobians(0.0, x, u, dfdx, dfdu);
  Matrix dhdx(2, 3);
  plant.OutputJacobian(x, dhdx);

  Matrix fd_dfdx(3, 3);
  CentralDifferenceJacobian(
      [&](const VectorConstRef& xp, VectorRef out) { plant.Dynamics(0.0, xp, u, out); }, x, 3,
      fd_dfdx);
  Matrix fd_dfdu(3, 2);
  CentralDifferenceJacobian(
      [&](const VectorConstRef& up, VectorRef out) { plant.Dynamics(0.0, x, up, out); }, u, 3,
      fd_dfdu);
  Matrix fd_dhdx(2, 3);
  CentralDifferenceJacobian([&](const VectorConstRef& xp, VectorRef out) { plant.Output(xp, out); },
                            x, 2, fd_dhdx);

  // f is linear in u (away from the kink) and trigonometric in theta: its third theta-derivative
  // is at most 4 |u| max(1, 1 / l) <= 32 max|J| (|u| <= 2.9, max|J| >= 1 / (sqrt(2) l) from
  // domega/du). With h = cbrt(eps) max(1, |theta|) <= 3.8e-5 the truncation h^2 / 6 * 32 max|J|
  // is below 8e-9 max|J|, the rounding eps |f| / h below 2e-10 max|J|; 3e-8 gives ~4x margin.
  const double scale = std::max({1.0, dfdx.cwiseAbs().maxCoeff(), dfdu.cwiseAbs().maxCoeff()});
  const double tolerance = 3e-8 * scale;
  EXPECT_LT((dfdx - fd_dfdx).cwiseAbs().maxCoeff(), tolerance) << "x = " << x.transpose()
                                                                << ", u = " << u.transpose();
  EXPECT_LT((dfdu - fd_dfdu).cwiseAbs().maxCoeff(), tolerance) << "x = " << x.transpose()
                                                                << ", u = " << u.transpose();
  // h is trigonometric with amplitude l: the same bound with scale max(1, l).
  const double output_tolerance = 3e-8 * std::max(1.0, plant.lookahead_distance());
  EXPECT_LT((dhdx - fd_dhdx).cwiseAbs().maxCoeff(), output_tolerance) << "x = " << x.transpose();
}

TEST(UnicyclePointAheadPlantTest, JacobiansAgreeWithFiniteDifferences) {
  RandomPoints points(kSeed + 2);
  for (const double l : {0.03, 0.5, 2.0}) {
    const UnicyclePointAheadPlant plant(l);
    for (int sample = 0; sample < 100; ++sample) {
      ExpectJacobiansMatchFiniteDifferences(plant, points.State(), points.Input(2.0));
    }
  }
}

TEST(UnicyclePointAheadPlantTest, ClippedJacobiansAgreeWithFiniteDifferencesAwayFromTheKink) {
  const double v_max = 0.5;
  const UnicyclePointAheadPlant plant(0.03, v_max);
  RandomPoints points(kSeed + 3);
  int clipped_samples = 0;
  int tested_samples = 0;
  while (tested_samples < 200) {
    const Vector x = points.State();
    const Vector u = points.Input(1.5);
    const double raw_speed = std::cos(x[2]) * u[0] + std::sin(x[2]) * u[1];
    // A finite-difference step moves raw_speed by at most |u| h ~ 1e-4: stay 1e-2 away.
    if (std::abs(std::abs(raw_speed) - v_max) < 1e-2) continue;
    ++tested_samples;
    ExpectJacobiansMatchFiniteDifferences(plant, x, u);
    if (std::abs(raw_speed) > v_max) {
      ++clipped_samples;
      // The clipped speed is constant: px' and py' no longer depend on u.
      Matrix dfdx(3, 3);
      Matrix dfdu(3, 2);
      plant.DynamicsJacobians(0.0, x, u, dfdx, dfdu);
      EXPECT_EQ(dfdu.topRows(2), Matrix::Zero(2, 2));
    }
  }
  EXPECT_GT(clipped_samples, 20);
  EXPECT_LT(clipped_samples, 180);
}

TEST(UnicyclePointAheadPlantTest, RejectsBadArguments) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto expect_invalid = [](double l, double v_max, const std::string& expected) {
    try {
      UnicyclePointAheadPlant plant(l, v_max);
      ADD_FAILURE() << "no exception for l = " << l << ", v_max = " << v_max;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
    }
  };
  expect_invalid(0.0, 1.0, "lookahead_distance = 0");
  expect_invalid(-0.03, 1.0, "lookahead_distance = -0.03");
  expect_invalid(nan, 1.0, "lookahead_distance = nan");
  expect_invalid(kInfinity, 1.0, "lookahead_distance = inf");
  expect_invalid(0.03, 0.0, "speed_limit = 0");
  expect_invalid(0.03, -1.0, "speed_limit = -1");
  expect_invalid(0.03, nan, "speed_limit = nan");
  expect_invalid(0.03, -kInfinity, "speed_limit = -inf");
  EXPECT_NO_THROW(UnicyclePointAheadPlant(0.03, kInfinity));
}

}  // namespace
}  // namespace lookahead
