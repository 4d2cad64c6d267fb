// Second derivatives of plants and the second-order discrete sensitivities of euler and rk4,
// against central differences of exact first derivatives (the plants' Jacobians, the library
// integrators' own sensitivities) on an expression plant the toolkit does not ship, and exact
// zeros on an LTI plant.

#include "lookahead/prediction/second_order_sensitivities.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lookahead/expression/expression_plant.h"
#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/duffing_plant.h"
#include "test_utilities/expect_invalid_argument.h"

namespace lookahead {
namespace {

// Three states, two inputs, products and sines in f and h: every kind of second derivative
// (x x, x u, u u) is nonzero somewhere.
ExpressionPlantSpec ThreeStateSpec() {
  ExpressionPlantSpec spec;
  spec.name = "three-state-products";
  spec.states = {"x1", "x2", "x3"};
  spec.inputs = {"u1", "u2"};
  spec.parameters = {{"a", 0.7}};
  spec.f = {"x2*x3 + sin(u1)", "-sin(x1)*x3 + u1*u2", "-a*x3 + x1^2*u2 + cos(x2)"};
  spec.h = {"x1 + x2*x3", "sin(x3)*x1"};
  return spec;
}

// Central-difference step for a derivative of exact first derivatives: truncation
// O(delta^2 |third derivative|) ~ 1e-8 against rounding O(eps / delta) ~ 2e-12.
constexpr double kDelta = 1e-4;
// Tolerance of the comparisons with those differences (relative to the largest entry).
constexpr double kDifferenceTolerance = 1e-7;

double RelativeMaxError(const Matrix& actual, const Matrix& expected) {
  return (actual - expected).cwiseAbs().maxCoeff() /
         std::max(1.0, expected.cwiseAbs().maxCoeff());
}

// d2f by central differences of DynamicsJacobians, in Plant's layout.
Matrix DifferencedDynamicsHessians(const Plant& plant, const Vector& x, const Vector& u) {
  const int n = plant.state_dimension();
  const int k = plant.input_dimension();
  const int m = n + k;
  Matrix d2f(m, n * m);
  for (int a = 0; a < m; ++a) {
    Matrix jacobian[2] = {Matrix(n, m), Matrix(n, m)};
    for (int side = 0; side < 2; ++side) {
      Vector xs = x;
      Vector us = u;
      const double step = side == 0 ? kDelta : -kDelta;
      if (a < n) xs[a] += step; else us[a - n] += step;
      plant.DynamicsJacobians(0.0, xs, us, jacobian[side].leftCols(n),
                              jacobian[side].rightCols(k));
    }
    const Matrix derivative = (jacobian[0] - jacobian[1]) / (2.0 * kDelta);  // d J / dz_a
    for (int i = 0; i < n; ++i) d2f.col(i * m + a) = derivative.row(i).transpose();
  }
  return d2f;
}

Matrix DifferencedOutputHessians(const Plant& plant, const Vector& x) {
  const int n = plant.state_dimension();
  const int p = plant.output_dimension();
  Matrix d2h(n, p * n);
  for (int a = 0; a < n; ++a) {
    Matrix plus(p, n);
    Matrix minus(p, n);
    Vector xs = x;
    xs[a] += kDelta;
    plant.OutputJacobian(xs, plus);
    xs[a] = x[a] - kDelta;
    plant.OutputJacobian(xs, minus);
    const Matrix derivative = (plus - minus) / (2.0 * kDelta);
    for (int i = 0; i < p; ++i) d2h.col(i * n + a) = derivative.row(i).transpose();
  }
  return d2h;
}

// d2x(t1) by central differences of the library integrator's own [S_x S_u].
Matrix DifferencedSensitivities(const Plant& plant, const std::string& scheme, int steps,
                                double t0, double t1, const Vector& x0, const Vector& u) {
  const int n = plant.state_dimension();
  const int k = plant.input_dimension();
  const int m = n + k;
  IntegratorConfig config;
  config.name = scheme;
  config.step_count = steps;
  const auto integrator = MakeIntegrator(config);
  Matrix d2x(m, n * m);
  for (int a = 0; a < m; ++a) {
    Matrix s[2] = {Matrix(n, m), Matrix(n, m)};
    for (int side = 0; side < 2; ++side) {
      Vector x = x0;
      Vector us = u;
      const double step = side == 0 ? kDelta : -kDelta;
      if (a < n) x[a] += step; else us[a - n] += step;
      integrator->AdvanceWithSensitivities(plant, t0, t1, us, x, s[side].leftCols(n),
                                           s[side].rightCols(k));
    }
    const Matrix derivative = (s[0] - s[1]) / (2.0 * kDelta);
    for (int i = 0; i < n; ++i) d2x.col(i * m + a) = derivative.row(i).transpose();
  }
  return d2x;
}

TEST(PlantSecondDerivatives, ExpressionPlantHessiansMatchDifferencesOfItsJacobians) {
  for (const std::string evaluator : {"tape", "muparser"}) {
    ExpressionPlantSpec spec = ThreeStateSpec();
    spec.evaluator = evaluator;
    const ExpressionPlant plant(spec);
    ASSERT_TRUE(plant.has_second_derivatives());
    const Vector x = (Vector(3) << 0.4, -0.9, 1.3).finished();
    const Vector u = (Vector(2) << 0.6, -0.35).finished();
    Matrix d2f(5, 15);
    plant.DynamicsSecondDerivatives(0.0, x, u, d2f);
    EXPECT_LT(RelativeMaxError(d2f, DifferencedDynamicsHessians(plant, x, u)),
              kDifferenceTolerance) << evaluator;
    // Spot checks against the hand derivative: d2 f_2/dx1 dx3 = -cos x1, d2 f_3/du2 dx1 = 2 x1.
    EXPECT_NEAR(d2f(0, 5 + 2), -std::cos(x[0]), 1e-15);
    EXPECT_NEAR(d2f(4, 10 + 0), 2.0 * x[0], 1e-15);
    Matrix d2h(3, 6);
    plant.OutputSecondDerivatives(x, d2h);
    EXPECT_LT(RelativeMaxError(d2h, DifferencedOutputHessians(plant, x)), kDifferenceTolerance);
    EXPECT_NEAR(d2h(1, 2), 1.0, 1e-15);  // d2 (x2 x3) / dx2 dx3
  }
}

TEST(PlantSecondDerivatives, PendulumIsWrittenOutAndLtiIsZero) {
  const InvertedPendulumPlant pendulum(1.3, 0.2);
  ASSERT_TRUE(pendulum.has_second_derivatives());
  const Vector x = (Vector(2) << 0.8, -0.4).finished();
  const Vector u = (Vector(1) << 0.3).finished();
  Matrix d2f(3, 6);
  pendulum.DynamicsSecondDerivatives(0.0, x, u, d2f);
  EXPECT_LT(RelativeMaxError(d2f, DifferencedDynamicsHessians(pendulum, x, u)),
            kDifferenceTolerance);
  EXPECT_DOUBLE_EQ(d2f(0, 3), -1.3 * std::sin(0.8));
  const LtiPlant lti = MakeRandomStableLti(3, 2, 7);
  ASSERT_TRUE(lti.has_second_derivatives());
  Matrix lti_d2f = Matrix::Constant(5, 15, 1.0);
  lti.DynamicsSecondDerivatives(0.0, Vector::Ones(3), Vector::Ones(2), lti_d2f);
  EXPECT_TRUE(lti_d2f.isZero(0.0));
  Matrix lti_d2h = Matrix::Constant(3, 6, 1.0);
  lti.OutputSecondDerivatives(Vector::Ones(3), lti_d2h);
  EXPECT_TRUE(lti_d2h.isZero(0.0));
}

TEST(PlantSecondDerivatives, PlantWithoutThemIsRefusedByName) {
  const test::DuffingPlant duffing;
  EXPECT_FALSE(duffing.has_second_derivatives());
  Matrix d2f(3, 6);
  test::ExpectInvalidArgument(
      [&] { duffing.DynamicsSecondDerivatives(0.0, Vector::Zero(2), Vector::Zero(1), d2f); },
      "plant 'duffing' has no second derivatives");
  test::ExpectInvalidArgument(
      [&] { SecondOrderSensitivityIntegrator(duffing, SecondOrderScheme::kEuler); },
      "plant 'duffing' has no second derivatives");
  test::ExpectInvalidArgument([] { ParseSecondOrderScheme("cvodes-bdf"); },
                              "integrator = cvodes-bdf");
}

TEST(SecondOrderSensitivities, EulerAndRk4MatchDifferencesOfTheIntegratorsSensitivities) {
  const ExpressionPlant plant(ThreeStateSpec());
  const Vector x0 = (Vector(3) << 0.4, -0.9, 1.3).finished();
  const Vector u = (Vector(2) << 0.6, -0.35).finished();
  const double t0 = 0.25;
  const double t1 = 1.45;
  for (const std::string scheme : {"euler", "rk4"}) {
    const int steps = scheme == "euler" ? 40 : 12;
    const SecondOrderSensitivities result =
        ComputeSecondOrderSensitivities(plant, scheme, t0, t1, steps, x0, u);
    // The first-order part is the library integrator's (same grid, same scheme).
    IntegratorConfig config;
    config.name = scheme;
    config.step_count = steps;
    const auto integrator = MakeIntegrator(config);
    Vector x = x0;
    Matrix dx_dx0(3, 3);
    Matrix dx_du(3, 2);
    integrator->AdvanceWithSensitivities(plant, t0, t1, u, x, dx_dx0, dx_du);
    EXPECT_LT((result.x - x).cwiseAbs().maxCoeff(), 1e-13 * std::max(1.0, x.norm())) << scheme;
    EXPECT_LT(RelativeMaxError(result.dx_dx0, dx_dx0), 1e-13) << scheme;
    EXPECT_LT(RelativeMaxError(result.dx_du, dx_du), 1e-13) << scheme;
    const Matrix differenced = DifferencedSensitivities(plant, scheme, steps, t0, t1, x0, u);
    ASSERT_GT(differenced.cwiseAbs().maxCoeff(), 0.1) << scheme;  // a nonlinear map
    EXPECT_LT(RelativeMaxError(result.d2x, differenced), kDifferenceTolerance) << scheme;
    for (int i = 0; i < 3; ++i) {  // each Hessian symmetric
      const Matrix hessian = result.d2x.middleCols(i * 5, 5);
      EXPECT_LT((hessian - hessian.transpose()).cwiseAbs().maxCoeff(), 1e-12) << scheme;
    }
  }
}

TEST(SecondOrderSensitivities, StepSizeSettingsFollowTheIntegratorsGrid) {
  // A step size that does not divide the interval: the last step is shortened, as in
  // FixedStepGrid, so the result equals the integrator configured with that step size.
  const InvertedPendulumPlant plant;
  const Vector x0 = (Vector(2) << 0.5, 0.1).finished();
  const Vector u = (Vector(1) << -0.2).finished();
  SecondOrderSensitivityIntegrator second(plant, SecondOrderScheme::kRk4);
  FixedStepSettings settings;
  settings.step_size = 0.07;
  SecondOrderSensitivities result;
  second.Integrate(0.0, 1.0, settings, x0, u, result);
  IntegratorConfig config;
  config.name = "rk4";
  config.step_size = 0.07;
  Vector x = x0;
  Matrix dx_dx0(2, 2);
  Matrix dx_du(2, 1);
  MakeIntegrator(config)->AdvanceWithSensitivities(plant, 0.0, 1.0, u, x, dx_dx0, dx_du);
  EXPECT_LT((result.x - x).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT(RelativeMaxError(result.dx_dx0, dx_dx0), 1e-13);
}

TEST(SecondOrderSensitivities, LtiSecondDerivativesAreExactlyZero) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 11);
  for (const std::string scheme : {"euler", "rk4"}) {
    const SecondOrderSensitivities result = ComputeSecondOrderSensitivities(
        plant, scheme, 0.0, 0.8, 20, Vector::Constant(4, 0.3), Vector::Constant(2, -1.0));
    EXPECT_EQ(result.d2x.rows(), 6);
    EXPECT_EQ(result.d2x.cols(), 24);
    EXPECT_TRUE(result.d2x.isZero(0.0)) << scheme;
  }
}

TEST(SecondOrderSensitivities, BadArgumentsAreRefusedByName) {
  const InvertedPendulumPlant plant;
  SecondOrderSensitivityIntegrator integrator(plant, SecondOrderScheme::kEuler);
  SecondOrderSensitivities out;
  const Vector x0 = Vector::Zero(2);
  const Vector u = Vector::Zero(1);
  test::ExpectInvalidArgument([&] { integrator.Integrate(1.0, 1.0, 10, x0, u, out); }, "t1");
  test::ExpectInvalidArgument([&] { integrator.Integrate(0.0, 1.0, 0, x0, u, out); },
                              "step_count");
  test::ExpectInvalidArgument(
      [&] { integrator.Integrate(0.0, 1.0, 10, Vector::Zero(3), u, out); }, "x0");
  test::ExpectInvalidArgument(
      [&] { integrator.Integrate(0.0, 1.0, 10, x0, Vector::Constant(1, NAN), out); }, "u");
}

}  // namespace
}  // namespace lookahead
