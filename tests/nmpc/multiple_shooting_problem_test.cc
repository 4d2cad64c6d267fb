// The multiple-shooting NLP's derivatives against central finite differences of its own
// functions, on a plant the toolkit does not ship (a Duffing oscillator with a nonlinear
// output), and its layout.

#include "lookahead/nmpc/multiple_shooting_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/duffing_plant.h"
#include "test_utilities/expect_invalid_argument.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

using test::V;

// Central differences with step 1e-6: truncation O(1e-12) times the third derivative, rounding
// O(eps / 1e-6) ~ 2e-10 times the function's size.
constexpr double kShootingFdStep = 1e-6;

IntegratorConfig ShootingRk4(int steps) {
  IntegratorConfig config;
  config.name = "rk4";
  config.step_count = steps;
  return config;
}

NmpcOptions ShootingOptions() {
  NmpcOptions options;
  options.horizon_steps = 4;
  options.output_weight = V({2.0});
  options.input_change_weight = V({0.3});
  options.terminal_weight = 3.0;
  return options;
}

// A point away from any structure: every state and input entry seeded at random.
Vector RandomPoint(const MultipleShootingProblem& problem, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  Vector w(problem.variable_count());
  for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = entry(generator);
  return w;
}

struct ShootingFixture {
  test::DuffingPlant plant;
  SinusoidReference reference{V({0.2}), V({0.5}), 1.3};
  MultipleShootingProblem problem{plant, reference, ShootingRk4(5), 0.1, ShootingOptions()};
  ShootingFixture() { problem.SetStage(0.7, V({0.4, -0.3}), V({0.25})); }
};

TEST(MultipleShootingProblemTest, ConstraintJacobianIsTheFiniteDifferenceOfTheConstraints) {
  ShootingFixture fixture;
  MultipleShootingProblem& problem = fixture.problem;
  const Vector w = RandomPoint(problem, 7);
  const Matrix jacobian = problem.DenseJacobian(w);
  Matrix differences(problem.constraint_count(), problem.variable_count());
  Vector plus(problem.constraint_count()), minus(problem.constraint_count());
  for (Eigen::Index j = 0; j < w.size(); ++j) {
    Vector shifted = w;
    shifted(j) += kShootingFdStep;
    problem.Constraints(shifted, plus);
    shifted(j) = w(j) - kShootingFdStep;
    problem.Constraints(shifted, minus);
    differences.col(j) = (plus - minus) / (2.0 * kShootingFdStep);
  }
  EXPECT_LT((jacobian - differences).cwiseAbs().maxCoeff(), 1e-8)
      << "analytic\n" << jacobian << "\nfinite differences\n" << differences;
  // The blocks that are not identities are the integrator's sensitivities, never zero here.
  EXPECT_GT(jacobian.block(2, 0, 2, 2).cwiseAbs().maxCoeff(), 0.5);
}

TEST(MultipleShootingProblemTest, CostGradientIsTheFiniteDifferenceOfTheCost) {
  ShootingFixture fixture;
  MultipleShootingProblem& problem = fixture.problem;
  const Vector w = RandomPoint(problem, 11);
  Vector gradient(w.size());
  problem.CostGradient(w, gradient);
  for (Eigen::Index j = 0; j < w.size(); ++j) {
    Vector shifted = w;
    shifted(j) += kShootingFdStep;
    const double plus = problem.Cost(shifted);
    shifted(j) = w(j) - kShootingFdStep;
    const double minus = problem.Cost(shifted);
    EXPECT_NEAR(gradient(j), (plus - minus) / (2.0 * kShootingFdStep), 1e-8) << "entry " << j;
  }
}

// For an LTI plant (linear h) the Gauss-Newton Hessian is the cost's Hessian: the central
// difference of the gradient, exact for a quadratic up to rounding.
TEST(MultipleShootingProblemTest, GaussNewtonHessianOfAnLtiPlantIsTheCostHessian) {
  const Matrix a = (Matrix(2, 2) << 0.0, 1.0, -2.0, -0.5).finished();
  const LtiPlant plant(a, (Matrix(2, 1) << 0.0, 1.0).finished(),
                       (Matrix(1, 2) << 1.0, 0.3).finished());
  const SinusoidReference reference(V({0.1}), V({0.4}), 0.9);
  MultipleShootingProblem problem(plant, reference, ShootingRk4(3), 0.2, ShootingOptions());
  problem.SetStage(0.0, V({0.1, 0.2}), V({-0.4}));
  const Vector w = RandomPoint(problem, 3);
  Vector values(static_cast<Eigen::Index>(problem.hessian_nonzeros()));
  const double factor = 0.7;
  problem.HessianValues(w, factor, values);
  Matrix hessian = Matrix::Zero(w.size(), w.size());
  for (std::size_t e = 0; e < problem.hessian_nonzeros(); ++e) {
    const int row = problem.hessian_rows()[e];
    const int column = problem.hessian_columns()[e];
    ASSERT_GE(row, column) << "the lower triangle only";
    hessian(row, column) += values(static_cast<Eigen::Index>(e));
    if (row != column) hessian(column, row) += values(static_cast<Eigen::Index>(e));
  }
  Vector plus(w.size()), minus(w.size());
  for (Eigen::Index j = 0; j < w.size(); ++j) {
    Vector shifted = w;
    shifted(j) += kShootingFdStep;
    problem.CostGradient(shifted, plus);
    shifted(j) = w(j) - kShootingFdStep;
    problem.CostGradient(shifted, minus);
    const Vector column = factor * (plus - minus) / (2.0 * kShootingFdStep);
    EXPECT_LT((hessian.col(j) - column).cwiseAbs().maxCoeff(), 1e-7) << "column " << j;
  }
}

TEST(MultipleShootingProblemTest, LayoutAndBoundsFollowTheHorizon) {
  ShootingFixture fixture;
  const MultipleShootingProblem& problem = fixture.problem;
  EXPECT_EQ(problem.variable_count(), 4 * 3 + 2);
  EXPECT_EQ(problem.constraint_count(), 5 * 2);
  NmpcOptions options = ShootingOptions();
  options.input_lower = V({-0.5});
  options.input_upper = V({0.75});
  MultipleShootingProblem boxed(fixture.plant, fixture.reference, ShootingRk4(5), 0.1, options);
  Vector lower(boxed.variable_count()), upper(boxed.variable_count());
  boxed.VariableBounds(lower, upper);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(lower(boxed.input_offset(i)), -0.5);
    EXPECT_EQ(upper(boxed.input_offset(i)), 0.75);
    EXPECT_TRUE(std::isinf(lower(boxed.state_offset(i))));
  }
}

TEST(MultipleShootingProblemTest, BadSettingsAreRefusedByName) {
  ShootingFixture fixture;
  IntegratorConfig adaptive;
  adaptive.name = "cvodes-bdf";
  test::ExpectInvalidArgument(
      [&] {
        MultipleShootingProblem(fixture.plant, fixture.reference, adaptive, 0.1,
                                ShootingOptions());
      },
      "interval_integrator.name = \"cvodes-bdf\"");
  test::ExpectInvalidArgument(
      [&] {
        MultipleShootingProblem(fixture.plant, fixture.reference, ShootingRk4(5), -0.1,
                                ShootingOptions());
      },
      "sample_period = -0.1");
  const SinusoidReference two(V({0.0, 0.0}), V({1.0, 1.0}), 1.0);
  test::ExpectInvalidArgument(
      [&] { MultipleShootingProblem(fixture.plant, two, ShootingRk4(5), 0.1, ShootingOptions()); },
      "reference dimension size = 2");
  test::ExpectInvalidArgument([&] { fixture.problem.SetStage(0.0, V({1.0}), V({0.0})); },
                              "measured_state size = 1");
}

}  // namespace
}  // namespace lookahead
