// Expression forms of the built-in plants: made into an ExpressionPlant, each equals the
// compiled plant in f, df/dx, df/du, h and dh/dx at random points, for the case-file types
// lti (a random one, a plant the toolkit does not ship), position, single-integrator,
// inverted-pendulum, quadrotor and unicycle-point-ahead.
//
// Tolerance 1e-15, relative to the largest entry of the compared vector or matrix: both sides
// are exact formulas evaluated in double, but in different orders (GiNaC's derivatives are
// expanded differently from the hand-written ones, F/m*b1 against (F/m)*b1, tan against
// sin/cos, Eigen's matrix-vector sums against the tape's), so they differ by a few roundings
// of unit roundoff 1.1e-16 at the scale of the largest term; 1e-15 is 9 of them, and a wrong
// sign, factor or term is off by far more.
#include "lookahead/expression/builtin_expression_forms.h"

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_utilities/duffing_plant.h"

namespace lookahead {
namespace {

constexpr double kFormTolerance = 1e-15;
constexpr int kFormPoints = 200;

double FormDifference(const Matrix& actual, const Matrix& expected) {
  const double scale = expected.lpNorm<Eigen::Infinity>();
  return (actual - expected).lpNorm<Eigen::Infinity>() / (scale > 0.0 ? scale : 1.0);
}

// f, df/dx, df/du, h, dh/dx of the expression form against the compiled plant at random
// points with entries uniform in [-spread, spread] (plus offset on the inputs).
void ExpectSameModel(const Plant& compiled, double spread, const Vector& input_offset) {
  const std::optional<ExpressionPlantSpec> spec = BuiltinExpressionForm(compiled);
  ASSERT_TRUE(spec.has_value()) << compiled.name();
  EXPECT_EQ(spec->name, compiled.name());
  const auto expression = MakeExpressionPlant(*spec);
  const int n = compiled.state_dimension(), k = compiled.input_dimension();
  const int p = compiled.output_dimension();
  ASSERT_EQ(expression->state_dimension(), n);
  ASSERT_EQ(expression->input_dimension(), k);
  ASSERT_EQ(expression->output_dimension(), p);
  std::mt19937_64 random(20261222);
  std::uniform_real_distribution<double> entry(-spread, spread);
  for (int point = 0; point < kFormPoints; ++point) {
    const Vector x = Vector::NullaryExpr(n, [&] { return entry(random); });
    const Vector u = input_offset + Vector::NullaryExpr(k, [&] { return entry(random); });
    Vector f1(n), f2(n), y1(p), y2(p);
    Matrix a1(n, n), a2(n, n), b1(n, k), b2(n, k), c1(p, n), c2(p, n);
    compiled.Dynamics(0.0, x, u, f1);
    expression->Dynamics(0.0, x, u, f2);
    compiled.DynamicsJacobians(0.0, x, u, a1, b1);
    expression->DynamicsJacobians(0.0, x, u, a2, b2);
    compiled.Output(x, y1);
    expression->Output(x, y2);
    compiled.OutputJacobian(x, c1);
    expression->OutputJacobian(x, c2);
    EXPECT_LE(FormDifference(f2, f1), kFormTolerance) << compiled.name() << " f at " << point;
    EXPECT_LE(FormDifference(a2, a1), kFormTolerance) << compiled.name() << " df/dx at " << point;
    EXPECT_LE(FormDifference(b2, b1), kFormTolerance) << compiled.name() << " df/du at " << point;
    EXPECT_LE(FormDifference(y2, y1), kFormTolerance) << compiled.name() << " h at " << point;
    EXPECT_LE(FormDifference(c2, c1), kFormTolerance) << compiled.name() << " dh/dx at " << point;
  }
}

TEST(BuiltinExpressionFormsTest, RandomLtiWithOffsetAndZeroEntries) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> entry(-3.0, 3.0);
  Matrix A = Matrix::NullaryExpr(4, 4, [&] { return entry(random); });
  Matrix B = Matrix::NullaryExpr(4, 2, [&] { return entry(random); });
  Matrix C = Matrix::NullaryExpr(3, 4, [&] { return entry(random); });
  Vector d = Vector::NullaryExpr(4, [&] { return entry(random); });
  A(1, 2) = 0.0;  // a zero entry gives no term
  B.row(3).setZero();
  C(2, 0) = 0.0;
  d(0) = 0.0;
  const LtiPlant plant(A, B, C, d, "lti");
  const ExpressionPlantSpec spec = LtiExpressionForm(plant);
  EXPECT_EQ(spec.parameters.size(), static_cast<std::size_t>(16 - 1 + 8 - 2 + 12 - 1 + 4 - 1));
  ExpectSameModel(plant, 5.0, Vector::Zero(2));
}

TEST(BuiltinExpressionFormsTest, PositionAndSingleIntegrator) {
  ExpectSameModel(MakePositionWithDrag(-0.7, 0.3), 5.0, Vector::Zero(1));
  ExpectSameModel(MakeSingleIntegrator(3), 5.0, Vector::Zero(3));
}

TEST(BuiltinExpressionFormsTest, InvertedPendulum) {
  ExpectSameModel(InvertedPendulumPlant(1.3, 0.25), 3.0, Vector::Zero(1));
}

TEST(BuiltinExpressionFormsTest, QuadrotorWithDrag) {
  // Attitudes within 1.2 rad of level (far from gimbal lock), thrust around hover.
  const QuadrotorPlant plant(1.4, 9.81, 0.3);
  ExpectSameModel(plant, 1.2, (Vector(4) << plant.hover_thrust(), 0.0, 0.0, 0.0).finished());
}

TEST(BuiltinExpressionFormsTest, UnicyclePointAhead) {
  ExpectSameModel(UnicyclePointAheadPlant(0.05), 3.0, Vector::Zero(2));
}

TEST(BuiltinExpressionFormsTest, RefusesSpeedLimitAndOtherPlants) {
  EXPECT_THROW(
      {
        try {
          UnicyclePointAheadExpressionForm(UnicyclePointAheadPlant(0.03, 2.0));
        } catch (const std::invalid_argument& error) {
          EXPECT_NE(std::string(error.what()).find("speed_limit = 2"), std::string::npos)
              << error.what();
          throw;
        }
      },
      std::invalid_argument);
  EXPECT_FALSE(BuiltinExpressionForm(test::DuffingPlant()).has_value());
  const auto expression = MakeExpressionPlant(InvertedPendulumExpressionForm(InvertedPendulumPlant()));
  EXPECT_FALSE(BuiltinExpressionForm(*expression).has_value());
}

}  // namespace
}  // namespace lookahead
