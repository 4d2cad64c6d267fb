// The exact Lagrangian Hessian of the multiple-shooting NLP (NmpcOptions::hessian = "exact"):
// against central differences of the Lagrangian's gradient on a plant the toolkit does not
// ship (a Duffing oscillator with a nonlinear output, given its second derivatives here), its
// structure, IPOPT's iterations with it on the pendulum against L-BFGS, and its refusals.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>
#include <random>

#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/integrators/integrator.h"
#include "lookahead/nmpc/multiple_shooting_problem.h"
#include "lookahead/nmpc/nmpc_controller.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "test_utilities/duffing_plant.h"
#include "test_utilities/expect_invalid_argument.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

using test::V;

constexpr double kDuffingBeta = 0.5;
constexpr double kDuffingGamma = 0.1;

// test::DuffingPlant with its second derivatives written out: of f, only
// d2f_2/dx1^2 = -6 beta x1; of h = x1 + gamma x1 x2, d2h/dx1dx2 = gamma.
class SecondOrderDuffing final : public Plant {
 public:
  std::string name() const override { return "duffing-second-order"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    duffing_.Dynamics(t, x, u, xdot);
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override {
    duffing_.DynamicsJacobians(t, x, u, dfdx, dfdu);
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { duffing_.Output(x, y); }
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const override {
    duffing_.OutputJacobian(x, dhdx);
  }
  bool has_second_derivatives() const override { return true; }
  void DynamicsSecondDerivatives(double, const VectorConstRef& x, const VectorConstRef&,
                                 MatrixRef d2f) const override {
    d2f.setZero();
    d2f(0, 3) = -6.0 * kDuffingBeta * x(0);  // f_2's Hessian starts at column m = 3
  }
  void OutputSecondDerivatives(const VectorConstRef&, MatrixRef d2h) const override {
    d2h.setZero();
    d2h(0, 1) = kDuffingGamma;
    d2h(1, 0) = kDuffingGamma;
  }

 private:
  test::DuffingPlant duffing_{kDuffingBeta, 0.2, kDuffingGamma};
};

IntegratorConfig ExactHessianRk4(int steps) {
  IntegratorConfig config;
  config.name = "rk4";
  config.step_count = steps;
  return config;
}

NmpcOptions ExactHessianOptions() {
  NmpcOptions options;
  options.horizon_steps = 4;
  options.output_weight = V({2.0});
  options.input_change_weight = V({0.3});
  options.terminal_weight = 3.0;
  options.hessian = "exact";
  return options;
}

Vector SeededEntries(Eigen::Index size, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  Vector v(size);
  for (Eigen::Index i = 0; i < size; ++i) v(i) = entry(generator);
  return v;
}

// grad L = objective_factor grad J + (dc/dw)^T lambda.
Vector LagrangianGradient(MultipleShootingProblem& problem, const Vector& w, double factor,
                          const Vector& lambda) {
  Vector gradient(w.size());
  problem.CostGradient(w, gradient);
  return factor * gradient + problem.DenseJacobian(w).transpose() * lambda;
}

void ExpectHessianIsTheDifferenceOfTheGradient(const IntegratorConfig& integrator,
                                               unsigned seed) {
  const SecondOrderDuffing plant;
  const SinusoidReference reference(V({0.2}), V({0.5}), 1.3);
  MultipleShootingProblem problem(plant, reference, integrator, 0.1, ExactHessianOptions());
  problem.SetStage(0.7, V({0.4, -0.3}), V({0.25}));
  // States of order 1 (the cubic's curvature -6 beta x1 is then of order 1 too).
  const Vector w = 1.5 * SeededEntries(problem.variable_count(), seed);
  const Vector lambda = 2.0 * SeededEntries(problem.constraint_count(), seed + 1);
  const double factor = 0.7;
  const Matrix hessian = problem.DenseLagrangianHessian(w, factor, lambda);
  // Central differences of the exact gradient with step 1e-5: truncation ~ 1e-10 times the
  // third derivative, rounding ~ eps |grad L| / 1e-5 ~ 1e-10; 1e-6 relative is far above both.
  constexpr double step = 1e-5;
  Matrix differences(w.size(), w.size());
  for (Eigen::Index j = 0; j < w.size(); ++j) {
    Vector shifted = w;
    shifted(j) += step;
    const Vector plus = LagrangianGradient(problem, shifted, factor, lambda);
    shifted(j) = w(j) - step;
    const Vector minus = LagrangianGradient(problem, shifted, factor, lambda);
    differences.col(j) = (plus - minus) / (2.0 * step);
  }
  const double scale = differences.cwiseAbs().maxCoeff();
  EXPECT_LT((hessian - differences).cwiseAbs().maxCoeff(), 1e-6 * scale)
      << integrator.name << ": exact\n" << hessian << "\ncentral differences\n" << differences;
  // The constraints' curvature is in it: the x_1 block differs from the cost's alone.
  const Matrix cost_only = problem.DenseLagrangianHessian(w, factor, Vector::Zero(lambda.size()));
  EXPECT_GT((hessian - cost_only).cwiseAbs().maxCoeff(), 1e-3 * scale);
}

TEST(NmpcExactHessianTest, LagrangianHessianIsTheDifferenceOfItsGradient) {
  ExpectHessianIsTheDifferenceOfTheGradient(ExactHessianRk4(5), 21);
  IntegratorConfig euler;
  euler.name = "euler";
  euler.step_size = 0.025;
  ExpectHessianIsTheDifferenceOfTheGradient(euler, 31);
}

TEST(NmpcExactHessianTest, StructureIsTheLowerTriangleOfTheStageBlocks) {
  const SecondOrderDuffing plant;
  const SinusoidReference reference(V({0.2}), V({0.5}), 1.3);
  MultipleShootingProblem problem(plant, reference, ExactHessianRk4(2), 0.1,
                                  ExactHessianOptions());
  // N m (m + 1) / 2 + n (n + 1) / 2 + (N - 1) k with N = 4, n = 2, k = 1, m = 3.
  EXPECT_EQ(problem.lagrangian_hessian_nonzeros(), 4u * 6u + 3u + 3u);
  std::vector<std::pair<int, int>> seen;
  for (std::size_t e = 0; e < problem.lagrangian_hessian_nonzeros(); ++e) {
    const int row = problem.lagrangian_hessian_rows()[e];
    const int column = problem.lagrangian_hessian_columns()[e];
    EXPECT_GE(row, column) << "entry " << e << ": the lower triangle only";
    seen.emplace_back(row, column);
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end()) << "an entry twice";
  NmpcOptions gauss_newton = ExactHessianOptions();
  gauss_newton.hessian = "gauss-newton";
  MultipleShootingProblem other(plant, reference, ExactHessianRk4(2), 0.1, gauss_newton);
  EXPECT_EQ(other.lagrangian_hessian_nonzeros(), 0u);
  Vector values(1);
  test::ExpectInvalidArgument(
      [&] {
        other.LagrangianHessianValues(Vector::Zero(other.variable_count()), 1.0,
                                      Vector::Zero(other.constraint_count()), values);
      },
      "hessian = \"gauss-newton\"");
}

TEST(NmpcExactHessianTest, PlantOrIntegratorWithoutSecondDerivativesIsRefusedByName) {
  const test::DuffingPlant first_order;
  const SinusoidReference reference(V({0.2}), V({0.5}), 1.3);
  test::ExpectInvalidArgument(
      [&] {
        MultipleShootingProblem(first_order, reference, ExactHessianRk4(2), 0.1,
                                ExactHessianOptions());
      },
      "hessian = \"exact\"");
  test::ExpectInvalidArgument(
      [&] {
        NmpcController(first_order, reference, ExactHessianRk4(2), 0.1, ExactHessianOptions());
      },
      "plant \"duffing\" has none");
  const SecondOrderDuffing plant;
  IntegratorConfig odeint;
  odeint.name = "odeint-rk4";
  odeint.step_count = 2;
  test::ExpectInvalidArgument(
      [&] { MultipleShootingProblem(plant, reference, odeint, 0.1, ExactHessianOptions()); },
      "interval_integrator.name = \"odeint-rk4\"");
}

// Total IPOPT iterations over a short closed loop of the pendulum tracking a sine, and the
// inputs applied.
struct PendulumSolves {
  int iterations = 0;
  std::vector<double> inputs;
};

PendulumSolves PendulumLoop(const std::string& hessian) {
  const InvertedPendulumPlant plant;
  const SinusoidReference reference(V({0.0}), V({0.5}), 1.0);
  NmpcOptions options;
  options.horizon_steps = 10;
  options.output_weight = V({10.0});
  options.input_change_weight = V({0.01});
  options.tolerance = 1e-9;
  options.max_iterations = 500;
  options.hessian = hessian;
  NmpcController controller(plant, reference, ExactHessianRk4(4), 0.1, options);
  auto integrator = MakeIntegrator(ExactHessianRk4(4));
  Vector x = V({0.3, 0.0});
  Vector u = V({0.0});
  PendulumSolves solves;
  for (int j = 0; j < 5; ++j) {
    const double t = j * 0.1;
    const NmpcSolveReport& report = controller.Solve(t, x, u);
    EXPECT_TRUE(report.applied) << hessian << " at solve " << j << ": " << report.status;
    solves.iterations += report.iterations;
    u = report.input;
    solves.inputs.push_back(u(0));
    integrator->Advance(plant, t, t + 0.1, u, x);
  }
  return solves;
}

TEST(NmpcExactHessianTest, PendulumConvergesInNoMoreIterationsThanLimitedMemory) {
  const PendulumSolves exact = PendulumLoop("exact");
  const PendulumSolves limited = PendulumLoop("limited-memory");
  std::printf("pendulum, 5 warm-started solves: exact %d iterations, limited-memory %d\n",
              exact.iterations, limited.iterations);
  EXPECT_LE(exact.iterations, limited.iterations);
  // The same optimum: both solve to 1e-9, the inputs agree far within the loop's scale.
  for (std::size_t j = 0; j < exact.inputs.size(); ++j) {
    EXPECT_NEAR(exact.inputs[j], limited.inputs[j], 1e-5) << "solve " << j;
  }
}

}  // namespace
}  // namespace lookahead
