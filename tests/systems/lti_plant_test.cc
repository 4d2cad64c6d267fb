#include "lookahead/systems/lti_plant.h"
#include "lookahead/analysis/spectral.h"
#include "test_utilities/numeric_constants.h"
#include "test_utilities/expect_invalid_argument.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace lookahead {
namespace {

using test::ExpectInvalidArgument;
using test::kEps;
using test::kInfinity;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ThreeStateExample {
  Matrix A{{-1.0, 2.0, 0.5}, {0.0, -3.0, 1.0}, {4.0, 0.25, -2.0}};
  Matrix B{{1.0, 0.0}, {-2.0, 3.0}, {0.5, 0.5}};
  Matrix C{{1.0, -1.0, 2.0}, {0.0, 0.5, 1.0}};
  Vector d{{0.1, -0.2, 0.3}};
  Vector x{{0.7, -1.1, 2.3}};
  Vector u{{-0.4, 1.9}};
};

TEST(LtiPlantTest, DynamicsIsAxPlusBuPlusD) {
  const ThreeStateExample example;
  const LtiPlant plant(example.A, example.B, example.C, example.d, "example");
  EXPECT_EQ(plant.name(), "example");
  EXPECT_EQ(plant.state_dimension(), 3);
  EXPECT_EQ(plant.input_dimension(), 2);
  EXPECT_EQ(plant.output_dimension(), 2);
  Vector xdot(3);
  plant.Dynamics(0.0, example.x, example.u, xdot);
  for (int i = 0; i < 3; ++i) {
    double expected = example.d[i];
    for (int j = 0; j < 3; ++j) expected += example.A(i, j) * example.x[j];
    for (int j = 0; j < 2; ++j) expected += example.B(i, j) * example.u[j];
    // Sums of six products of O(1) terms, evaluated in another order: a few eps of |terms| ~ 10.
    EXPECT_NEAR(xdot[i], expected, 16 * 10 * kEps) << "row " << i;
  }
}

TEST(LtiPlantTest, IsAutonomous) {
  const ThreeStateExample example;
  const LtiPlant plant(example.A, example.B, example.C, example.d, "example");
  Vector at_zero(3);
  Vector at_later(3);
  plant.Dynamics(0.0, example.x, example.u, at_zero);
  plant.Dynamics(12.5, example.x, example.u, at_later);
  EXPECT_EQ(at_zero, at_later);
}

TEST(LtiPlantTest, OffsetDefaultsToZero) {
  const ThreeStateExample example;
  const LtiPlant plant(example.A, example.B, example.C);
  EXPECT_EQ(plant.name(), "lti");
  EXPECT_EQ(plant.d(), Vector::Zero(3));
  Vector xdot(3);
  plant.Dynamics(0.0, Vector::Zero(3), Vector::Zero(2), xdot);
  EXPECT_EQ(xdot, Vector::Zero(3));
}

TEST(LtiPlantTest, JacobiansAreExactlyAAndB) {
  const ThreeStateExample example;
  const LtiPlant plant(example.A, example.B, example.C, example.d, "example");
  EXPECT_TRUE(plant.has_analytic_jacobians());
  EXPECT_TRUE(plant.has_analytic_output_jacobian());
  Matrix dfdx = Matrix::Constant(3, 3, kNaN);
  Matrix dfdu = Matrix::Constant(3, 2, kNaN);
  plant.DynamicsJacobians(0.0, example.x, example.u, dfdx, dfdu);
  EXPECT_EQ(dfdx, example.A);
  EXPECT_EQ(dfdu, example.B);
  Matrix dhdx = Matrix::Constant(2, 3, kNaN);
  plant.OutputJacobian(example.x, dhdx);
  EXPECT_EQ(dhdx, example.C);
}

TEST(LtiPlantTest, OutputIsCx) {
  const ThreeStateExample example;
  const LtiPlant plant(example.A, example.B, example.C, example.d, "example");
  Vector y(2);
  plant.Output(example.x, y);
  // C x by hand: (0.7 + 1.1 + 4.6, -0.55 + 2.3); a few eps of the terms' size ~ 5.
  EXPECT_NEAR(y[0], 6.4, 8 * 5 * kEps);
  EXPECT_NEAR(y[1], 1.75, 8 * 5 * kEps);
}

TEST(LtiPlantTest, AcceptsZeroInputs) {
  // k = 0 (B is n x 0): the autonomous x' = A x + d.
  const Matrix A{{-1.0}};
  const LtiPlant plant(A, Matrix(1, 0), Matrix{{1.0}}, Vector{{2.0}}, "no-input");
  EXPECT_EQ(plant.input_dimension(), 0);
  Vector xdot(1);
  plant.Dynamics(0.0, Vector{{3.0}}, Vector(0), xdot);
  EXPECT_EQ(xdot[0], -1.0);  // -3 + 2, exact
}

TEST(MakePositionWithDragTest, MatchesPaperEquation26) {
  // x1' = x2 - r, x2' = a x2 + u, y = x1.
  const double a = -1.0;
  const double r = 2.0;
  const LtiPlant plant = MakePositionWithDrag(a, r);
  EXPECT_EQ(plant.name(), "position-with-drag");
  EXPECT_EQ(plant.state_dimension(), 2);
  EXPECT_EQ(plant.input_dimension(), 1);
  EXPECT_EQ(plant.output_dimension(), 1);
  for (const Vector& x : {Vector{{0.0, 0.0}}, Vector{{0.3, -0.7}}, Vector{{-5.0, 4.25}}}) {
    for (const double u : {0.0, 1.5, -3.0}) {
      Vector xdot(2);
      plant.Dynamics(0.0, x, Vector{{u}}, xdot);
      // Two or three O(5) terms summed: a few eps of 10.
      EXPECT_NEAR(xdot[0], x[1] - r, 4 * 10 * kEps);
      EXPECT_NEAR(xdot[1], a * x[1] + u, 4 * 10 * kEps);
      Vector y(1);
      plant.Output(x, y);
      EXPECT_EQ(y[0], x[0]);
    }
  }
  Matrix dfdx(2, 2);
  Matrix dfdu(2, 1);
  plant.DynamicsJacobians(0.0, Vector::Zero(2), Vector::Zero(1), dfdx, dfdu);
  EXPECT_EQ(dfdx, (Matrix{{0.0, 1.0}, {0.0, a}}));
  EXPECT_EQ(dfdu, (Matrix{{0.0}, {1.0}}));
}

TEST(MakePositionWithDragTest, ZeroRampIsTheUntransformedPlant) {
  // y' = v, v' = a v + u.
  const LtiPlant plant = MakePositionWithDrag(0.5);
  Vector xdot(2);
  plant.Dynamics(0.0, Vector{{10.0, 2.0}}, Vector{{-1.0}}, xdot);
  EXPECT_EQ(xdot[0], 2.0);  // exact: small integers and halves
  EXPECT_EQ(xdot[1], 0.0);  // 0.5 * 2 - 1
}

TEST(MakePositionWithDragTest, RejectsNonFiniteArguments) {
  ExpectInvalidArgument([] { MakePositionWithDrag(kNaN); }, "a = nan");
  ExpectInvalidArgument([] { MakePositionWithDrag(-1.0, kInfinity); }, "ramp_slope = inf");
}

TEST(MakeSingleIntegratorTest, StateDerivativeIsTheInput) {
  const LtiPlant plant = MakeSingleIntegrator(3);
  EXPECT_EQ(plant.name(), "single-integrator");
  EXPECT_EQ(plant.state_dimension(), 3);
  EXPECT_EQ(plant.input_dimension(), 3);
  EXPECT_EQ(plant.output_dimension(), 3);
  const Vector x{{1.0, -2.0, 3.5}};
  const Vector u{{0.25, 4.0, -7.0}};
  Vector xdot(3);
  plant.Dynamics(0.0, x, u, xdot);
  EXPECT_EQ(xdot, u);  // 0 * x + 1 * u is exact
  Vector y(3);
  plant.Output(x, y);
  EXPECT_EQ(y, x);
}

TEST(MakeSingleIntegratorTest, RejectsNonPositiveDimension) {
  ExpectInvalidArgument([] { MakeSingleIntegrator(0); }, "dimension = 0");
  ExpectInvalidArgument([] { MakeSingleIntegrator(-2); }, "dimension = -2");
}

TEST(MakeRandomStableLtiTest, IsHurwitzWithRealPartsInRange) {
  for (int n = 1; n <= 6; ++n) {
    for (int k = 1; k <= n; ++k) {
      for (unsigned seed = 0; seed < 10; ++seed) {
        const LtiPlant plant = MakeRandomStableLti(n, k, seed);
        ASSERT_EQ(plant.A().rows(), n);
        ASSERT_EQ(plant.A().cols(), n);
        ASSERT_EQ(plant.B().rows(), n);
        ASSERT_EQ(plant.B().cols(), k);
        ASSERT_EQ(plant.C().rows(), k);
        ASSERT_EQ(plant.C().cols(), n);
        EXPECT_EQ(plant.d(), Vector::Zero(n));
        // A is normal (orthogonal similarity of a normal block-diagonal matrix), so its
        // eigenvalues are perfectly conditioned: errors ~ n eps ||A||; 100x margin.
        const double tolerance = 100 * n * kEps * std::max(1.0, plant.A().norm());
        for (const auto& eigenvalue : Eigenvalues(plant.A())) {
          EXPECT_GE(eigenvalue.real(), -3.0 - tolerance) << "n " << n << " seed " << seed;
          EXPECT_LE(eigenvalue.real(), -0.5 + tolerance) << "n " << n << " seed " << seed;
        }
      }
    }
  }
}

TEST(MakeRandomStableLtiTest, FourStateTwoInputCaseIsDense) {
  // The orthogonal similarity should mix the blocks: no structural zeros left in A.
  const LtiPlant plant = MakeRandomStableLti(4, 2, 42);
  EXPECT_GT(plant.A().cwiseAbs().minCoeff(), 0.0);
  EXPECT_EQ(plant.input_dimension(), 2);
  EXPECT_EQ(plant.name(), "random-stable-lti");
}

TEST(MakeRandomStableLtiTest, IsReproducibleForASeed) {
  const LtiPlant first = MakeRandomStableLti(4, 2, 7);
  const LtiPlant second = MakeRandomStableLti(4, 2, 7);
  EXPECT_EQ(first.A(), second.A());
  EXPECT_EQ(first.B(), second.B());
  EXPECT_EQ(first.C(), second.C());
}

// The draws come in the documented order (D, the matrix whose QR gives Q, then C, then B, each
// column by column), whatever order a compiler evaluates a call's arguments in: C and B equal,
// bit for bit, the draws of the same seed replayed here.
TEST(MakeRandomStableLtiTest, DrawsCBeforeBInTheDocumentedOrder) {
  for (const int n : {3, 4}) {
    const int k = 2;
    const unsigned seed = 7;
    std::mt19937 generator(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> decay(0.5, 3.0);
    for (int i = 0; i + 1 < n; i += 2) {
      decay(generator);
      normal(generator);
    }
    if (n % 2 == 1) decay(generator);
    for (int i = 0; i < n * n; ++i) normal(generator);
    Matrix C(k, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < k; ++i) C(i, j) = normal(generator);
    Matrix B(n, k);
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < n; ++i) B(i, j) = normal(generator);
    const LtiPlant plant = MakeRandomStableLti(n, k, seed);
    EXPECT_EQ(plant.C(), C) << "n " << n;
    EXPECT_EQ(plant.B(), B) << "n " << n;
  }
}

TEST(MakeRandomStableLtiTest, DiffersAcrossSeeds) {
  const LtiPlant first = MakeRandomStableLti(4, 2, 7);
  const LtiPlant second = MakeRandomStableLti(4, 2, 8);
  EXPECT_GT((first.A() - second.A()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT((first.B() - second.B()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT((first.C() - second.C()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(MakeRandomStableLtiTest, RejectsBadDimensions) {
  ExpectInvalidArgument([] { MakeRandomStableLti(0, 1, 1); }, "n = 0");
  ExpectInvalidArgument([] { MakeRandomStableLti(-3, 1, 1); }, "n = -3");
  ExpectInvalidArgument([] { MakeRandomStableLti(4, 0, 1); }, "k = 0");
  ExpectInvalidArgument([] { MakeRandomStableLti(4, 5, 1); }, "k = 5");
}

TEST(LtiPlantValidationTest, RejectsBadShapes) {
  const ThreeStateExample e;
  ExpectInvalidArgument([] { LtiPlant(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0)); },
                        "Invalid LtiPlant: A rows = 0");
  ExpectInvalidArgument([&] { LtiPlant(Matrix::Zero(3, 2), e.B, e.C); },
                        "Invalid LtiPlant: A shape = 3x2");
  ExpectInvalidArgument([&] { LtiPlant(e.A, Matrix::Zero(2, 2), e.C); },
                        "Invalid LtiPlant: B shape = 2x2");
  ExpectInvalidArgument([&] { LtiPlant(e.A, e.B, Matrix::Zero(2, 4)); },
                        "Invalid LtiPlant: C shape = 2x4");
  ExpectInvalidArgument([&] { LtiPlant(e.A, e.B, e.C, Vector::Zero(2), "x"); },
                        "Invalid LtiPlant: d size = 2");
}

TEST(LtiPlantValidationTest, RejectsNonFiniteEntries) {
  const ThreeStateExample e;
  Matrix bad_A = e.A;
  bad_A(1, 2) = kNaN;
  ExpectInvalidArgument([&] { LtiPlant(bad_A, e.B, e.C); }, "A(1,2) = nan");
  Matrix bad_B = e.B;
  bad_B(2, 0) = kInfinity;
  ExpectInvalidArgument([&] { LtiPlant(e.A, bad_B, e.C); }, "B(2,0) = inf");
  Matrix bad_C = e.C;
  bad_C(0, 1) = -kInfinity;
  ExpectInvalidArgument([&] { LtiPlant(e.A, e.B, bad_C); }, "C(0,1) = -inf");
  Vector bad_d = e.d;
  bad_d[2] = kNaN;
  ExpectInvalidArgument([&] { LtiPlant(e.A, e.B, e.C, bad_d, "x"); }, "d[2] = nan");
}

}  // namespace
}  // namespace lookahead
