// The exact Lagrangian Hessian of the multiple-shooting NLP allocates nothing once made: IPOPT
// calls it at every iteration. Counted by test_utilities/allocation_counter (it replaces malloc).

#include <gtest/gtest.h>

#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/nmpc/multiple_shooting_problem.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "test_utilities/allocation_counter.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

using test::V;

TEST(NmpcHessianAllocationTest, LagrangianHessianValuesAllocatesNothing) {
  const InvertedPendulumPlant plant;
  const SinusoidReference reference(V({0.5}), V({0.4}), 1.0);
  IntegratorConfig rk4;
  rk4.name = "rk4";
  rk4.step_count = 3;
  NmpcOptions options;
  options.horizon_steps = 6;
  options.hessian = "exact";
  MultipleShootingProblem problem(plant, reference, rk4, 0.05, options);
  problem.SetStage(0.2, V({0.3, -0.1}), V({0.1}));
  Vector w = Vector::LinSpaced(problem.variable_count(), -0.5, 0.7);
  const Vector lambda = Vector::LinSpaced(problem.constraint_count(), 1.0, -2.0);
  Vector values(static_cast<Eigen::Index>(problem.lagrangian_hessian_nonzeros()));
  problem.LagrangianHessianValues(w, 0.8, lambda, values);  // sizes the integrator's result
  w *= 1.1;
  const long before = test::AllocationCount();
  problem.LagrangianHessianValues(w, 0.8, lambda, values);
  const long after = test::AllocationCount();
  EXPECT_EQ(after - before, 0);
  test::Escape(values.data());
  EXPECT_TRUE(values.allFinite());
}

}  // namespace
}  // namespace lookahead
