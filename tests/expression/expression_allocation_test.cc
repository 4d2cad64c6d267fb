// No heap allocation per evaluation of an expression plant (in double and in extended
// precision) or reference, nor per lookahead on one, once its evaluators exist. Like
// tests/performance/allocation_test.cc, this executable links test_utilities/allocation_counter,
// which replaces malloc, calloc and realloc to count every allocation.
#include <gtest/gtest.h>

#include <string>

#include "lookahead/expression/expression_plant.h"
#include "lookahead/expression/expression_reference.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/systems/extended_precision_model.h"
#include "test_utilities/allocation_counter.h"

namespace lookahead {
namespace {

constexpr int kEvaluations = 50;

ExpressionPlantSpec ArmSpec() {  // n = 3, k = 1, p = 1, with a rational and an exp term
  ExpressionPlantSpec spec;
  spec.states = {"q", "w", "i"};
  spec.inputs = {"v"};
  spec.parameters = {{"g", 9.81}, {"c", 0.1}, {"r", 2.0}};
  spec.f = {"w", "-g*sin(q) - c*w/(1 + w^2) + i", "(v - r*i)*exp(-q^2)"};
  spec.h = {"q"};
  return spec;
}

TEST(ExpressionAllocationTest, CounterSeesOperatorNew) {
  const long before = test::AllocationCount();
  { const std::string s(100, 'x'); EXPECT_EQ(s.size(), 100u); }
  EXPECT_GE(test::AllocationCount() - before, 1);
}

TEST(ExpressionAllocationTest, PlantFunctionsDoNotAllocate) {
  const auto plant = MakeExpressionPlant(ArmSpec());
  const Vector x = Vector::Constant(3, 0.2);
  const Vector u = Vector::Constant(1, 0.5);
  Vector f(3), y(1);
  Matrix dfdx(3, 3), dfdu(3, 1), dhdx(1, 3);
  const long before = test::AllocationCount();
  for (int i = 0; i < kEvaluations; ++i) {
    plant->Dynamics(0.0, x, u, f);
    plant->DynamicsJacobians(0.0, x, u, dfdx, dfdu);
    plant->DynamicsAndJacobians(0.0, x, u, f, dfdx, dfdu);
    plant->Output(x, y);
    plant->OutputJacobian(x, dhdx);
  }
  EXPECT_EQ(test::AllocationCount() - before, 0);
}

TEST(ExpressionAllocationTest, ExtendedPrecisionModelDoesNotAllocate) {
  // cpp_bin_float_50 keeps its digits inline; the first call may set up Boost's constants.
  const auto plant = MakeExpressionPlant(ArmSpec());
  const std::shared_ptr<const ExtendedPrecisionModel> model = plant->extended_precision_model();
  ASSERT_NE(model, nullptr);
  const ExtendedVector x = ExtendedVector::Constant(3, ExtendedReal(0.2));
  const ExtendedVector u = ExtendedVector::Constant(1, ExtendedReal(0.5));
  ExtendedVector f(3), y(1);
  ExtendedMatrix dfdx(3, 3), dfdu(3, 1), dhdx(1, 3);
  const ExtendedReal t = 0;
  const auto evaluate = [&] {
    model->Dynamics(t, x, u, f);
    model->DynamicsAndJacobians(t, x, u, f, dfdx, dfdu);
    model->Output(x, y);
    model->OutputJacobian(x, dhdx);
  };
  evaluate();
  const long before = test::AllocationCount();
  for (int i = 0; i < kEvaluations; ++i) evaluate();
  EXPECT_EQ(test::AllocationCount() - before, 0);
}

TEST(ExpressionAllocationTest, LookaheadsDoNotAllocate) {
  const auto plant = MakeExpressionPlant(ArmSpec());
  for (const std::string integrator : {"euler", "rk4", "odeint-rk4"}) {
    for (const bool with_state_jacobian : {false, true}) {
      PredictorConfig config;
      config.horizon = 0.15;
      config.lookahead.name = integrator;
      config.lookahead.step_count = 100;
      Predictor predictor(*plant, config);
      const Vector x = Vector::Constant(3, 0.1);
      const Vector u = Vector::Constant(1, 0.2);
      predictor.Predict(0.0, x, u, with_state_jacobian);  // first use may size scratch
      const long before = test::AllocationCount();
      for (int i = 0; i < kEvaluations; ++i) predictor.Predict(0.01 * i, x, u, with_state_jacobian);
      EXPECT_EQ(test::AllocationCount() - before, 0) << integrator << " dg/dx " << with_state_jacobian;
    }
  }
}

TEST(ExpressionAllocationTest, ReferenceDoesNotAllocate) {
  ExpressionReferenceSpec spec;
  spec.r = {"c + sin(t)^2", "exp(-t)*t"};
  spec.parameters = {{"c", 0.5}};
  const auto reference = MakeExpressionReference(spec);
  Vector r(2), r_dot(2);
  const long before = test::AllocationCount();
  for (int i = 0; i < kEvaluations; ++i) {
    reference->Value(0.1 * i, r);
    reference->Derivative(0.1 * i, r_dot);
  }
  EXPECT_EQ(test::AllocationCount() - before, 0);
}

}  // namespace
}  // namespace lookahead
