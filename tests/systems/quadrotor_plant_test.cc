// QuadrotorPlant: hover is an equilibrium, the dynamics at hand-worked attitudes, the analytic
// Jacobians against central differences at seeded random states, and the output.

#include "lookahead/systems/quadrotor_plant.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "lookahead/systems/finite_difference_jacobian.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

Vector QuadrotorDynamics(const QuadrotorPlant& plant, const Vector& x, const Vector& u) {
  Vector xdot(9);
  plant.Dynamics(0.0, x, u, xdot);
  return xdot;
}

TEST(QuadrotorPlantTest, SizesAndName) {
  const QuadrotorPlant plant;
  EXPECT_EQ(plant.name(), "quadrotor");
  EXPECT_EQ(plant.state_dimension(), 9);
  EXPECT_EQ(plant.input_dimension(), 4);
  EXPECT_EQ(plant.output_dimension(), 4);
  EXPECT_EQ(plant.hover_thrust(), 9.81);
}

// Hover at any position and yaw with thrust m g and zero rates: f = 0 to rounding of g (the
// thrust direction's third entry is cos 0 cos 0 = 1 exactly, so zero exactly).
TEST(QuadrotorPlantTest, HoverIsAnEquilibriumAtAnyPositionAndYaw) {
  const QuadrotorPlant plant(1.3, 9.81, 0.1);
  for (double yaw : {0.0, 0.7, -2.5}) {
    Vector x = Vector::Zero(9);
    x << 0.4, -1.2, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, yaw;
    const Vector u = (Vector(4) << plant.hover_thrust(), 0.0, 0.0, 0.0).finished();
    EXPECT_LE(QuadrotorDynamics(plant, x, u).lpNorm<Eigen::Infinity>(), 4.0 * kEps * 9.81)
        << "yaw " << yaw;
  }
}

// Pitch theta = pi/6, no roll or yaw: thrust tilts into +x, a = F/m (sin, 0, cos) - g e3;
// the body rates map to Euler rates by W (phi = 0: phi' = p + r tan theta, theta' = q,
// psi' = r / cos theta). Values by hand; 16 eps covers sin/cos rounding.
TEST(QuadrotorPlantTest, TiltedThrustAndEulerRatesAtAKnownAttitude) {
  const QuadrotorPlant plant(2.0, 10.0, 0.0);
  const double theta = std::numbers::pi / 6;
  Vector x = Vector::Zero(9);
  x(3) = 1.0;  // vx
  x(7) = theta;
  const Vector u = (Vector(4) << 8.0, 0.1, 0.2, 0.3).finished();
  const Vector xdot = QuadrotorDynamics(plant, x, u);
  const double tolerance = 16.0 * kEps * 10.0;
  EXPECT_NEAR(xdot(0), 1.0, tolerance);
  EXPECT_NEAR(xdot(3), 4.0 * 0.5, tolerance);
  EXPECT_NEAR(xdot(4), 0.0, tolerance);
  EXPECT_NEAR(xdot(5), 4.0 * std::sqrt(3.0) / 2 - 10.0, tolerance);
  EXPECT_NEAR(xdot(6), 0.1 + 0.3 / std::sqrt(3.0), tolerance);
  EXPECT_NEAR(xdot(7), 0.2, tolerance);
  EXPECT_NEAR(xdot(8), 0.3 / (std::sqrt(3.0) / 2), tolerance);
}

// Central differences have error O(h^2 f''') + O(eps f / h), about 1e-10 relative for these
// O(1) states at h = cbrt(eps); 1e-7 absolute leaves a wide margin while a wrong sign or a
// missing term (entries of order 1 to 10) fails by orders of magnitude.
TEST(QuadrotorPlantTest, AnalyticJacobiansMatchCentralDifferencesAtRandomStates) {
  const QuadrotorPlant plant(1.2, 9.81, 0.15);
  std::mt19937 generator(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vector x(9), u(4);
    for (int i = 0; i < 9; ++i) x(i) = 2.0 * unit(generator);
    x(6) = 0.8 * unit(generator);  // |roll|, |pitch| < 0.8 rad: far from gimbal lock
    x(7) = 0.8 * unit(generator);
    x(8) = 3.0 * unit(generator);
    u << 12.0 + 4.0 * unit(generator), unit(generator), unit(generator), unit(generator);
    Matrix dfdx(9, 9), dfdu(9, 4), fd_x(9, 9), fd_u(9, 4);
    plant.DynamicsJacobians(0.0, x, u, dfdx, dfdu);
    CentralDifferenceJacobian(
        [&](const VectorConstRef& z, VectorRef out) { plant.Dynamics(0.0, z, u, out); }, x, 9,
        fd_x);
    CentralDifferenceJacobian(
        [&](const VectorConstRef& z, VectorRef out) { plant.Dynamics(0.0, x, z, out); }, u, 9,
        fd_u);
    EXPECT_LE((dfdx - fd_x).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
    EXPECT_LE((dfdu - fd_u).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
    // DynamicsAndJacobians writes the same f as Dynamics.
    Vector xdot(9);
    plant.DynamicsAndJacobians(0.0, x, u, xdot, dfdx, dfdu);
    EXPECT_EQ(xdot, QuadrotorDynamics(plant, x, u));
  }
}

TEST(QuadrotorPlantTest, OutputIsPositionAndYawWithItsJacobian) {
  const QuadrotorPlant plant;
  Vector x(9);
  x << 1, 2, 3, 4, 5, 6, 0.1, 0.2, 0.3;
  Vector y(4);
  plant.Output(x, y);
  EXPECT_EQ(y, (Vector(4) << 1, 2, 3, 0.3).finished());
  Matrix dhdx(4, 9), fd(4, 9);
  plant.OutputJacobian(x, dhdx);
  CentralDifferenceJacobian([&](const VectorConstRef& z, VectorRef out) { plant.Output(z, out); },
                            x, 4, fd);
  EXPECT_LE((dhdx - fd).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(QuadrotorPlantTest, RejectsBadParameters) {
  EXPECT_THROW(QuadrotorPlant(0.0), std::invalid_argument);
  EXPECT_THROW(QuadrotorPlant(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(QuadrotorPlant(1.0, 9.81, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
