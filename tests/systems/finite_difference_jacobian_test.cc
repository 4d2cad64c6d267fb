#include "lookahead/systems/finite_difference_jacobian.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/systems/ode_system.h"
#include "lookahead/systems/plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

// eps^(2/3) ~ 3.7e-11: the error of a central difference with the cbrt(eps) step, relative to
// the scale of the function and its third derivative.
const double kCentralDifferenceError = std::pow(kEps, 2.0 / 3.0);

TEST(CentralDifferenceStepTest, IsCubeRootOfEpsilonForSmallCoordinates) {
  // Computed independently with pow; cbrt and pow agree to a couple of ulps.
  const double cube_root_epsilon = std::pow(kEps, 1.0 / 3.0);
  for (const double z : {0.0, 0.25, -0.5, 1.0, -1.0}) {
    EXPECT_NEAR(CentralDifferenceStep(z), cube_root_epsilon, 4 * kEps * cube_root_epsilon)
        << "z = " << z;
  }
  EXPECT_NEAR(cube_root_epsilon, 6.055454452393344e-06, 1e-20);  // 2^(-52/3), a few ulps
}

TEST(CentralDifferenceStepTest, ScalesWithLargeCoordinates) {
  const double cube_root_epsilon = std::pow(kEps, 1.0 / 3.0);
  for (const double z : {2.0, -4.0, 1e6, -3500.0}) {
    const double expected = cube_root_epsilon * std::abs(z);
    // A couple of ulps from cbrt versus pow and the product.
    EXPECT_NEAR(CentralDifferenceStep(z), expected, 4 * kEps * expected) << "z = " << z;
  }
}

// F(z) = (sin(z0) z1, exp(z1)), dF/dz = [[cos(z0) z1, sin(z0)], [0, exp(z1)]].
void SineExp(const VectorConstRef& z, VectorRef out) {
  out[0] = std::sin(z[0]) * z[1];
  out[1] = std::exp(z[1]);
}

Matrix SineExpJacobian(const Vector& z) {
  Matrix jacobian(2, 2);
  jacobian << std::cos(z[0]) * z[1], std::sin(z[0]), 0.0, std::exp(z[1]);
  return jacobian;
}

TEST(CentralDifferenceJacobianTest, MatchesAnalyticJacobianOfNonlinearFunction) {
  for (const Vector& z : {Vector{{0.7, 1.3}}, Vector{{-2.0, 0.1}}, Vector{{3.0, -1.5}}}) {
    Matrix jacobian(2, 2);
    CentralDifferenceJacobian(SineExp, z, 2, jacobian);
    const Matrix expected = SineExpJacobian(z);
    // Error ~ eps^(2/3) (|F'''| / 6 + |F|): here |F|, |F'''| <= exp(1.3) ~ 3.7 (times max(1,|z|)^2
    // <= 9 from the scaled step), so 100 eps^(2/3) ~ 4e-9 bounds it with margin.
    const double tolerance = 100 * kCentralDifferenceError;
    EXPECT_LT((jacobian - expected).cwiseAbs().maxCoeff(), tolerance) << "z = " << z.transpose();
  }
}

TEST(CentralDifferenceJacobianTest, IsSecondOrderNotFirstOrder) {
  // For F(z) = z^3 the central quotient is 3 z^2 + h^2 exactly; a forward difference would be
  // 3 z^2 + 3 z h + h^2. At z = 2, h = 2 cbrt(eps) ~ 1.2e-5, the forward error 7e-5 would be
  // far above the tolerance below.
  const auto cube = [](const VectorConstRef& z, VectorRef out) { out[0] = z[0] * z[0] * z[0]; };
  const Vector z{{2.0}};
  Matrix jacobian(1, 1);
  CentralDifferenceJacobian(cube, z, 1, jacobian);
  const double h = CentralDifferenceStep(2.0);
  // Rounding error eps |F| / h = eps 8 / 1.2e-5 ~ 1.5e-10; 10x margin.
  EXPECT_NEAR(jacobian(0, 0), 12.0 + h * h, 1.5e-9);
}

TEST(CentralDifferenceJacobianTest, WritesIntoABlockOfALargerMatrix) {
  // A column-major block has an outer stride larger than its row count.
  Matrix storage = Matrix::Constant(4, 5, -7.0);
  const Vector z{{0.7, 1.3}};
  CentralDifferenceJacobian(SineExp, z, 2, storage.block(1, 2, 2, 2));
  const Matrix expected = SineExpJacobian(z);
  EXPECT_LT((storage.block(1, 2, 2, 2) - expected).cwiseAbs().maxCoeff(),
            100 * kCentralDifferenceError);  // as in the nonlinear test above
  // Everything outside the block is untouched.
  Matrix outside = storage;
  outside.block(1, 2, 2, 2).setConstant(-7.0);
  EXPECT_EQ(outside, Matrix::Constant(4, 5, -7.0));
}

TEST(CentralDifferenceJacobianTest, HandlesNonSquareShapes) {
  // F: R^3 -> R^1, F = z0 z1 z2; dF = (z1 z2, z0 z2, z0 z1).
  const auto product = [](const VectorConstRef& z, VectorRef out) { out[0] = z[0] * z[1] * z[2]; };
  const Vector z{{1.5, -0.5, 2.0}};
  Matrix jacobian(1, 3);
  CentralDifferenceJacobian(product, z, 1, jacobian);
  const Matrix expected{{-1.0, 3.0, -0.75}};
  // F is linear in each coordinate separately: only rounding, eps |F| / h ~ 2e-10 at most.
  EXPECT_LT((jacobian - expected).cwiseAbs().maxCoeff(), 1e-9);
}

// Overrides only Dynamics and Output, so the finite-difference defaults supply the Jacobians.
// f(t, x, u) = (x1^2 + t sin(u0), x0 u1, exp(x2) u0 - t x0), h(x) = (x0 x1, cos(x2)).
class NonlinearTestPlant : public Plant {
 public:
  std::string name() const override { return "nonlinear-test"; }
  int state_dimension() const override { return 3; }
  int input_dimension() const override { return 2; }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot[0] = x[1] * x[1] + t * std::sin(u[0]);
    xdot[1] = x[0] * u[1];
    xdot[2] = std::exp(x[2]) * u[0] - t * x[0];
  }
  void Output(const VectorConstRef& x, VectorRef y) const override {
    y[0] = x[0] * x[1];
    y[1] = std::cos(x[2]);
  }

  static Matrix ExpectedDfdx(double t, const Vector& x, const Vector& u) {
    Matrix dfdx(3, 3);
    dfdx << 0.0, 2.0 * x[1], 0.0,  //
        u[1], 0.0, 0.0,            //
        -t, 0.0, std::exp(x[2]) * u[0];
    return dfdx;
  }
  static Matrix ExpectedDfdu(double t, const Vector& x, const Vector& u) {
    Matrix dfdu(3, 2);
    dfdu << t * std::cos(u[0]), 0.0,  //
        0.0, x[0],                    //
        std::exp(x[2]), 0.0;
    return dfdu;
  }
  static Matrix ExpectedDhdx(const Vector& x) {
    Matrix dhdx(2, 3);
    dhdx << x[1], x[0], 0.0,  //
        0.0, 0.0, -std::sin(x[2]);
    return dhdx;
  }
};

TEST(OdeSystemDefaultJacobiansTest, FiniteDifferenceDefaultsMatchAnalyticJacobians) {
  const NonlinearTestPlant plant;
  EXPECT_FALSE(plant.has_analytic_jacobians());
  EXPECT_FALSE(plant.has_analytic_output_jacobian());
  EXPECT_EQ(plant.output_dimension(), 2);
  const double t = 1.7;  // the default must evaluate f at the given time
  const Vector x{{0.4, -1.2, 0.9}};
  const Vector u{{0.3, 2.5}};
  Matrix dfdx(3, 3);
  Matrix dfdu(3, 2);
  plant.DynamicsJacobians(t, x, u, dfdx, dfdu);
  Matrix dhdx(2, 3);
  plant.OutputJacobian(x, dhdx);
  // |f|, |f'''| <= exp(0.9) * 2.5 ~ 6 here; 100 eps^(2/3) * 6 ~ 2e-8 bounds the FD error.
  const double tolerance = 600 * kCentralDifferenceError;
  EXPECT_LT((dfdx - NonlinearTestPlant::ExpectedDfdx(t, x, u)).cwiseAbs().maxCoeff(), tolerance);
  EXPECT_LT((dfdu - NonlinearTestPlant::ExpectedDfdu(t, x, u)).cwiseAbs().maxCoeff(), tolerance);
  EXPECT_LT((dhdx - NonlinearTestPlant::ExpectedDhdx(x)).cwiseAbs().maxCoeff(), tolerance);
}

// x' = -t x^3 with no input (k = 0): the default must leave the empty df/du alone.
class InputFreeSystem : public OdeSystem {
 public:
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 0; }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& /*u*/,
                VectorRef xdot) const override {
    xdot[0] = -t * x[0] * x[0] * x[0];
  }
};

TEST(OdeSystemDefaultJacobiansTest, HandlesSystemsWithoutInput) {
  const InputFreeSystem system;
  const Vector x{{1.1}};
  const Vector u(0);
  Matrix dfdx(1, 1);
  Matrix dfdu(1, 0);
  system.DynamicsJacobians(2.0, x, u, dfdx, dfdu);
  // df/dx = -3 t x^2 = -7.26; FD truncation h^2 |f'''| / 6 = h^2 t ~ 1e-10, 10x margin.
  EXPECT_NEAR(dfdx(0, 0), -3.0 * 2.0 * 1.1 * 1.1, 1e-9);
}

}  // namespace
}  // namespace lookahead
