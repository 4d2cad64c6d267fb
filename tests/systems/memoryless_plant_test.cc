#include "lookahead/systems/memoryless_plant.h"

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/systems/finite_difference_jacobian.h"
#include "test_utilities/expect_invalid_argument.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::ExpectInvalidArgument;
using test::kEps;

double EvaluateScalar(const MemorylessPlant& plant, double u) {
  Vector y(1);
  plant.Evaluate(Vector{{u}}, y);
  return y[0];
}

double ScalarJacobian(const MemorylessPlant& plant, double u) {
  Matrix jacobian(1, 1);
  plant.Jacobian(Vector{{u}}, jacobian);
  return jacobian(0, 0);
}

// Analytic Jacobian minus central differences of Evaluate, max abs entry.
double JacobianFiniteDifferenceGap(const MemorylessPlant& plant, const Vector& u) {
  const int k = plant.dimension();
  Matrix jacobian(k, k);
  plant.Jacobian(u, jacobian);
  Matrix fd_jacobian(k, k);
  CentralDifferenceJacobian(
      [&](const VectorConstRef& up, VectorRef out) { plant.Evaluate(up, out); }, u, k,
      fd_jacobian);
  return (jacobian - fd_jacobian).cwiseAbs().maxCoeff();
}

TEST(MakeCubicMemorylessPlantTest, ValuesAndDerivative) {
  const FunctionMemorylessPlant plant = MakeCubicMemorylessPlant();  // c = 1
  EXPECT_EQ(plant.name(), "cubic");
  EXPECT_EQ(plant.dimension(), 1);
  // Small integers and halves: exact in binary.
  EXPECT_EQ(EvaluateScalar(plant, 0.0), 0.0);
  EXPECT_EQ(EvaluateScalar(plant, 2.0), 10.0);      // 8 + 2
  EXPECT_EQ(EvaluateScalar(plant, -1.5), -4.875);   // -3.375 - 1.5
  EXPECT_EQ(ScalarJacobian(plant, 2.0), 13.0);      // 12 + 1
  EXPECT_EQ(ScalarJacobian(plant, -1.5), 7.75);     // 6.75 + 1
  const FunctionMemorylessPlant steep = MakeCubicMemorylessPlant(4.0);
  EXPECT_EQ(EvaluateScalar(steep, -2.0), -16.0);    // -8 - 8
  EXPECT_EQ(ScalarJacobian(steep, 0.0), 4.0);
}

TEST(MakeTanhMemorylessPlantTest, ValuesAndDerivative) {
  const FunctionMemorylessPlant plant = MakeTanhMemorylessPlant();  // c = 0.5
  EXPECT_EQ(plant.name(), "tanh");
  EXPECT_EQ(plant.dimension(), 1);
  EXPECT_EQ(EvaluateScalar(plant, 0.0), 0.0);
  EXPECT_EQ(ScalarJacobian(plant, 0.0), 1.5);  // sech^2(0) + 0.5, exact
  for (const double u : {-3.0, -0.4, 0.7, 5.0}) {
    // tanh(u) + 0.5 u and 1 - tanh^2(u) + 0.5 = sech^2(u) + 0.5, written via cosh here; libm
    // tanh/cosh are within an ulp or two, so 8 eps of the value's size.
    EXPECT_NEAR(EvaluateScalar(plant, u), std::tanh(u) + 0.5 * u, 8 * kEps * (1 + std::abs(u)));
    const double sech = 1.0 / std::cosh(u);
    EXPECT_NEAR(ScalarJacobian(plant, u), sech * sech + 0.5, 8 * kEps);
  }
}

TEST(MakeCoupledMemorylessPlantTest, ValuesAndJacobian) {
  const FunctionMemorylessPlant plant = MakeCoupledMemorylessPlant();
  EXPECT_EQ(plant.name(), "coupled");
  EXPECT_EQ(plant.dimension(), 2);
  Vector y(2);
  plant.Evaluate(Vector{{0.0, 0.0}}, y);
  EXPECT_EQ(y, Vector::Zero(2));
  // u = (1, -2): M u = (2 - 2, 0.5 - 3) = (0, -2.5), plus 0.1 (sin 1, sin(-2)).
  plant.Evaluate(Vector{{1.0, -2.0}}, y);
  EXPECT_NEAR(y[0], 0.1 * std::sin(1.0), 8 * kEps);  // a few roundings of O(2) terms
  EXPECT_NEAR(y[1], -2.5 + 0.1 * std::sin(-2.0), 8 * 3 * kEps);
  Matrix jacobian(2, 2);
  plant.Jacobian(Vector{{0.0, std::numbers::pi / 2}}, jacobian);
  // M + 0.1 diag(cos 0, cos(pi/2)) = [[2.1, 1], [0.5, 1.5 + ~6e-18]].
  EXPECT_NEAR(jacobian(0, 0), 2.1, 2 * kEps * 2.1);
  EXPECT_EQ(jacobian(0, 1), 1.0);
  EXPECT_EQ(jacobian(1, 0), 0.5);
  EXPECT_NEAR(jacobian(1, 1), 1.5, 2 * kEps * 1.5);
}

TEST(MemorylessPlantFactoriesTest, JacobiansAgreeWithFiniteDifferences) {
  const FunctionMemorylessPlant cubic = MakeCubicMemorylessPlant(0.3);
  const FunctionMemorylessPlant tanh_plant = MakeTanhMemorylessPlant(0.2);
  const FunctionMemorylessPlant coupled = MakeCoupledMemorylessPlant();
  for (double u = -4.0; u <= 4.0; u += 0.25) {
    // Cubic: the central quotient is g' + h^2 exactly, h = cbrt(eps) max(1, |u|) <= 2.5e-5, so
    // the gap is <= 6e-10 plus rounding eps |g| / h <= 6e-10; 1e-8 leaves >8x.
    EXPECT_LT(JacobianFiniteDifferenceGap(cubic, Vector{{u}}), 1e-8) << "u = " << u;
    // tanh: |g'''| <= 2, so truncation h^2 / 3 <= 2e-10 and rounding <= 1e-10; same bound.
    EXPECT_LT(JacobianFiniteDifferenceGap(tanh_plant, Vector{{u}}), 1e-8) << "u = " << u;
    for (double v = -4.0; v <= 4.0; v += 0.5) {
      // Coupled: 0.1 sin has |g'''| <= 0.1; the linear part only rounds (eps |g| / h).
      EXPECT_LT(JacobianFiniteDifferenceGap(coupled, Vector{{u, v}}), 1e-8)
          << "u = (" << u << ", " << v << ")";
    }
  }
}

TEST(MemorylessPlantFactoriesTest, JacobiansAreNonsingularOnAGrid) {
  const double c_cubic = 0.3;
  const double c_tanh = 0.2;
  const FunctionMemorylessPlant cubic = MakeCubicMemorylessPlant(c_cubic);
  const FunctionMemorylessPlant tanh_plant = MakeTanhMemorylessPlant(c_tanh);
  const FunctionMemorylessPlant coupled = MakeCoupledMemorylessPlant();
  for (double u = -10.0; u <= 10.0; u += 0.125) {
    // g' = 3 u^2 + c >= c and g' = sech^2 u + c >= c (a little rounding at c).
    EXPECT_GE(ScalarJacobian(cubic, u), c_cubic * (1 - 4 * kEps)) << "u = " << u;
    EXPECT_GE(ScalarJacobian(tanh_plant, u), c_tanh * (1 - 4 * kEps)) << "u = " << u;
    for (double v = -10.0; v <= 10.0; v += 0.125) {
      Matrix jacobian(2, 2);
      coupled.Jacobian(Vector{{u, v}}, jacobian);
      // det = (2 + 0.1 cos u)(1.5 + 0.1 cos v) - 0.5 >= 1.9 * 1.4 - 0.5 = 2.16.
      EXPECT_GE(jacobian.determinant(), 2.16 - 16 * kEps) << "u = (" << u << ", " << v << ")";
    }
  }
}

TEST(FunctionMemorylessPlantTest, ForwardsToTheCallables) {
  // g(u) = (u0 + 2 u1, 3 u1), dg/du = [[1, 2], [0, 3]].
  const FunctionMemorylessPlant plant(
      "linear", 2,
      [](const VectorConstRef& u, VectorRef y) {
        y[0] = u[0] + 2 * u[1];
        y[1] = 3 * u[1];
      },
      [](const VectorConstRef&, MatrixRef jacobian) { jacobian << 1, 2, 0, 3; });
  EXPECT_EQ(plant.name(), "linear");
  EXPECT_EQ(plant.dimension(), 2);
  Vector y(2);
  plant.Evaluate(Vector{{1.0, -1.0}}, y);
  EXPECT_EQ(y, (Vector{{-1.0, -3.0}}));
  Matrix jacobian(2, 2);
  plant.Jacobian(Vector{{1.0, -1.0}}, jacobian);
  EXPECT_EQ(jacobian, (Matrix{{1.0, 2.0}, {0.0, 3.0}}));
}

TEST(FunctionMemorylessPlantTest, RejectsBadConstruction) {
  const auto g = [](const VectorConstRef& u, VectorRef y) { y = u; };
  const auto dg = [](const VectorConstRef&, MatrixRef jacobian) { jacobian.setIdentity(); };
  ExpectInvalidArgument([&] { FunctionMemorylessPlant("p", 0, g, dg); }, "dimension = 0");
  ExpectInvalidArgument([&] { FunctionMemorylessPlant("p", -1, g, dg); }, "dimension = -1");
  ExpectInvalidArgument([&] { FunctionMemorylessPlant("p", 1, nullptr, dg); }, "g = empty");
  ExpectInvalidArgument([&] { FunctionMemorylessPlant("p", 1, g, nullptr); }, "dg_du = empty");
}

TEST(FunctionMemorylessPlantTest, RejectsWrongSizes) {
  const FunctionMemorylessPlant plant = MakeCoupledMemorylessPlant();
  Vector y(2);
  Vector short_y(1);
  Matrix jacobian(2, 2);
  Matrix wide_jacobian(2, 3);
  ExpectInvalidArgument([&] { plant.Evaluate(Vector::Zero(3), y); }, "u size = 3");
  ExpectInvalidArgument([&] { plant.Evaluate(Vector::Zero(2), short_y); }, "y size = 1");
  ExpectInvalidArgument([&] { plant.Jacobian(Vector::Zero(1), jacobian); }, "u size = 1");
  ExpectInvalidArgument([&] { plant.Jacobian(Vector::Zero(2), wide_jacobian); },
                        "jacobian shape = 2x3");
}

TEST(MemorylessPlantFactoriesTest, RejectNonPositiveCoefficients) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectInvalidArgument([] { MakeCubicMemorylessPlant(0.0); }, "c = 0");
  ExpectInvalidArgument([] { MakeCubicMemorylessPlant(-1.0); }, "c = -1");
  ExpectInvalidArgument([&] { MakeTanhMemorylessPlant(nan); }, "c = nan");
  ExpectInvalidArgument([] { MakeTanhMemorylessPlant(-0.5); }, "c = -0.5");
}

}  // namespace
}  // namespace lookahead
