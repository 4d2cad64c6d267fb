// Expression references: r(t) and the symbolic r'(t) against central differences, against
// closed forms (one of them the SinusoidReference of the same signal), and their description.
#include "lookahead/expression/expression_reference.h"

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/control/sinusoid_reference.h"

namespace lookahead {
namespace {

// The pendulum_sine target pi/6 + (pi/8) sin t and a second component with exp, log, powers.
ExpressionReferenceSpec TwoComponentSpec() {
  ExpressionReferenceSpec spec;
  spec.r = {"offset + amplitude*sin(omega*t + phase)", "t^2*exp(-t/3) + log(1 + t^2)"};
  spec.parameters = {{"offset", std::numbers::pi / 6},
                     {"amplitude", std::numbers::pi / 8},
                     {"omega", 1.3},
                     {"phase", 0.25}};
  return spec;
}

TEST(ExpressionReferenceTest, DerivativeAgreesWithCentralDifferences) {
  // Central differences of Value with h = 1e-5: truncation h^2 |r'''| / 6 ~ 2e-11 and rounding
  // eps |r| / h ~ 1e-11 for these signals of size O(1-10) on [-5, 20]; 1e-8 has margin.
  const auto reference = MakeExpressionReference(TwoComponentSpec());
  ASSERT_EQ(reference->dimension(), 2);
  std::mt19937 random(99u);
  std::uniform_real_distribution<double> time(-5.0, 20.0);
  const double h = 1e-5;
  for (int trial = 0; trial < 50; ++trial) {
    const double t = time(random);
    Vector plus(2), minus(2), derivative(2);
    reference->Value(t + h, plus);
    reference->Value(t - h, minus);
    reference->Derivative(t, derivative);
    const Vector difference = (plus - minus) / (2 * h);
    EXPECT_LE((derivative - difference).lpNorm<Eigen::Infinity>(), 1e-8) << "t = " << t;
  }
}

TEST(ExpressionReferenceTest, ValueAndDerivativeEqualTheirClosedForms) {
  // The first component is SinusoidReference's signal; the second has the closed form
  // r2' = (2t - t^2/3) e^{-t/3} + 2t / (1 + t^2). A few roundings apart: 1e-14 relative.
  const auto reference = MakeExpressionReference(TwoComponentSpec());
  const SinusoidReference sinusoid(Vector::Constant(1, std::numbers::pi / 6),
                                   Vector::Constant(1, std::numbers::pi / 8), 1.3, 0.25);
  for (const double t : {-2.0, 0.0, 0.7, 3.0, 12.5}) {
    Vector value(2), derivative(2), expected_value(1), expected_derivative(1);
    reference->Value(t, value);
    reference->Derivative(t, derivative);
    sinusoid.Value(t, expected_value);
    sinusoid.Derivative(t, expected_derivative);
    EXPECT_NEAR(value(0), expected_value(0), 1e-14 * std::abs(expected_value(0)));
    EXPECT_NEAR(derivative(0), expected_derivative(0),
                1e-14 * std::max(1.0, std::abs(expected_derivative(0))));
    const double r2 = t * t * std::exp(-t / 3) + std::log(1 + t * t);
    const double r2_dot = (2 * t - t * t / 3) * std::exp(-t / 3) + 2 * t / (1 + t * t);
    EXPECT_NEAR(value(1), r2, 1e-14 * std::max(1.0, std::abs(r2)));
    EXPECT_NEAR(derivative(1), r2_dot, 1e-14 * std::max(1.0, std::abs(r2_dot)));
  }
}

TEST(ExpressionReferenceTest, ConstantsAndPlainTimeHaveExactDerivatives) {
  ExpressionReferenceSpec spec;
  spec.r = {"c", "t", "3*t - 1"};
  spec.parameters = {{"c", 0.125}};
  const auto reference = MakeExpressionReference(spec);
  Vector value(3), derivative(3);
  reference->Value(2.5, value);
  reference->Derivative(2.5, derivative);
  EXPECT_EQ(value, Vector({{0.125, 2.5, 6.5}}));
  EXPECT_EQ(derivative, Vector({{0.0, 1.0, 3.0}}));
}

TEST(ExpressionReferenceTest, DescribeShowsTheExpressionsTheirDerivativesAndParameters) {
  const auto reference = MakeExpressionReference(TwoComponentSpec());
  const std::string description = reference->Describe();
  EXPECT_EQ(description.rfind("expression(r = [\"offset + amplitude*sin(omega*t + phase)\", ",
                              0),
            0u)
      << description;
  EXPECT_NE(description.find("r' = ["), std::string::npos) << description;
  EXPECT_NE(description.find("cos("), std::string::npos) << description;
  EXPECT_NE(description.find("omega = 1.3"), std::string::npos) << description;
  const auto& expression = dynamic_cast<const ExpressionReference&>(*reference);
  ASSERT_EQ(expression.derivative_expressions().size(), 2u);
  EXPECT_NE(expression.derivative_expressions()[0].find("cos("), std::string::npos)
      << expression.derivative_expressions()[0];
}

}  // namespace
}  // namespace lookahead
