#include "lookahead/simulation/memoryless_experiment.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/control/constant_reference.h"
#include "lookahead/control/sinusoid_reference.h"

namespace lookahead {
namespace {

// A plant the toolkit does not ship: y = sinh(u) + u (dg/du = cosh(u) + 1 >= 2).
FunctionMemorylessPlant SinhPlant() {
  return FunctionMemorylessPlant(
      "sinh", 1, [](const VectorConstRef& u, VectorRef y) { y(0) = std::sinh(u(0)) + u(0); },
      [](const VectorConstRef& u, MatrixRef j) { j(0, 0) = std::cosh(u(0)) + 1.0; });
}

// y = 2 u: the flow u' = alpha (r - 2u) / 2 makes e = r - y obey e' = r' - alpha e exactly.
FunctionMemorylessPlant DoublingPlant() {
  return FunctionMemorylessPlant(
      "double", 1, [](const VectorConstRef& u, VectorRef y) { y(0) = 2.0 * u(0); },
      [](const VectorConstRef&, MatrixRef j) { j(0, 0) = 2.0; });
}

TEST(RunNewtonRaphsonTest, ConvergesQuadraticallyOnAPlantThatIsNotBuiltIn) {
  const FunctionMemorylessPlant plant = SinhPlant();
  const Vector target = Vector::Constant(1, 3.0);
  const NewtonRaphsonRun run = RunNewtonRaphson(plant, target, Vector::Zero(1), 8);
  ASSERT_EQ(run.residuals.size(), 9u);
  ASSERT_EQ(run.iterates.size(), 9u);
  EXPECT_DOUBLE_EQ(run.residuals[0], 3.0);  // g(0) = 0
  // Newton's error obeys e_{n+1} ~ C e_n^2; from three residuals above rounding the estimate
  // log(e2/e1)/log(e1/e0) is 2 up to the O(e_n) correction of C: within 0.25.
  EXPECT_NEAR(run.observed_order, 2.0, 0.25);
  ASSERT_GE(run.iterations_to_tolerance, 1);
  const auto n = static_cast<std::size_t>(run.iterations_to_tolerance);
  EXPECT_LE(run.residuals[n], 1e-12 * 3.0);
  EXPECT_GT(run.residuals[n - 1], 1e-12 * 3.0);
  Vector y(1);
  plant.Evaluate(run.final_input, y);
  EXPECT_NEAR(y(0), 3.0, 1e-12 * 3.0);
}

TEST(RunNewtonRaphsonTest, RefusesBadArguments) {
  const FunctionMemorylessPlant plant = SinhPlant();
  EXPECT_THROW(RunNewtonRaphson(plant, Vector::Ones(2), Vector::Zero(1), 3),
               std::invalid_argument);
  EXPECT_THROW(RunNewtonRaphson(plant, Vector::Ones(1), Vector::Zero(1), -1),
               std::invalid_argument);
  EXPECT_THROW(RunNewtonRaphson(plant, Vector::Ones(1), Vector::Zero(1), 3, -1.0),
               std::invalid_argument);
}

TEST(RunMemorylessFlowTest, TracksASinusoidWithinTheContinuousLimitAndTheBound) {
  const FunctionMemorylessPlant plant = DoublingPlant();
  const double amplitude = 0.5, omega = 1.0, alpha = 5.0;
  const SinusoidReference reference(Vector::Constant(1, 1.0), Vector::Constant(1, amplitude),
                                    omega);
  MemorylessFlowSettings settings;
  settings.gain = GainSchedule(alpha);
  settings.t_final = 15.0;
  settings.sup_reference_rate = amplitude * omega;
  const MemorylessFlowRun run = RunMemorylessFlow(plant, reference, settings);
  ASSERT_FALSE(run.diverged);
  EXPECT_EQ(run.status, RunStatus::kCompleted);
  EXPECT_EQ(run.time.size(), 1501u);
  EXPECT_EQ(run.inputs.rows(), 1501);
  EXPECT_DOUBLE_EQ(run.time.back(), 15.0);
  EXPECT_DOUBLE_EQ(run.window_start, 10.0);
  EXPECT_DOUBLE_EQ(run.bound, amplitude * omega / alpha);
  EXPECT_TRUE(run.bound_holds);
  // Continuous flow: |e| -> |a| omega / sqrt(alpha^2 + omega^2) after the transient e^{-5t}
  // (e^{-50} by t = 10). Euler with dt = 0.01 changes the gain by O(alpha dt) = 5 %: 10 %.
  const double limit = amplitude * omega / std::hypot(alpha, omega);
  EXPECT_NEAR(run.limsup_error, limit, 0.1 * limit);
  EXPECT_LT(run.mean_abs_error, run.limsup_error);
  // Sample checks: y = 2u and the rate u' = alpha (r - y) / 2 at the recorded points.
  for (Eigen::Index i : {Eigen::Index{0}, Eigen::Index{700}, Eigen::Index{1500}}) {
    EXPECT_DOUBLE_EQ(run.outputs(i, 0), 2.0 * run.inputs(i, 0));
    EXPECT_NEAR(run.rates(i, 0), alpha * (run.references(i, 0) - run.outputs(i, 0)) / 2.0,
                1e-12);
  }
  EXPECT_EQ(run.loop.steps, 1500);  // dt = output step = 0.01
}

TEST(RunMemorylessFlowTest, ASingularJacobianEndsTheRunAsDivergedWithoutThrowing) {
  // y = u^3 from u0 = 0: dg/du = 0 at the first sample.
  const FunctionMemorylessPlant plant(
      "cube", 1, [](const VectorConstRef& u, VectorRef y) { y(0) = u(0) * u(0) * u(0); },
      [](const VectorConstRef& u, MatrixRef j) { j(0, 0) = 3.0 * u(0) * u(0); });
  const ConstantReference reference(Vector::Constant(1, 1.0));
  MemorylessFlowSettings settings;
  settings.t_final = 1.0;
  const MemorylessFlowRun run = RunMemorylessFlow(plant, reference, settings);
  EXPECT_TRUE(run.diverged);
  EXPECT_EQ(RunStatusName(run.status), "singular_jacobian");
  EXPECT_DOUBLE_EQ(run.divergence_time, 0.0);
  EXPECT_FALSE(run.divergence_reason.empty());
  EXPECT_TRUE(run.time.empty());
  EXPECT_EQ(run.inputs.rows(), 0);
  EXPECT_TRUE(std::isnan(run.limsup_error));
  EXPECT_TRUE(std::isnan(run.bound));  // no sup |r'| given
  EXPECT_FALSE(run.bound_holds);
}

void ExpectInvalidNaming(const MemorylessFlowSettings& settings, const std::string& field) {
  const FunctionMemorylessPlant plant = DoublingPlant();
  const ConstantReference reference(Vector::Constant(1, 1.0));
  try {
    RunMemorylessFlow(plant, reference, settings);
    ADD_FAILURE() << "no exception; expected one naming " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

TEST(RunMemorylessFlowTest, BadSettingsAreRefusedByName) {
  MemorylessFlowSettings settings;
  settings.t_final = 0.0;
  ExpectInvalidNaming(settings, "t_final");
  settings = {};
  settings.output_step = -0.01;
  ExpectInvalidNaming(settings, "output_step");
  settings = {};
  settings.window_start = 20.0;
  ExpectInvalidNaming(settings, "window_start");
  settings = {};
  settings.loop.step_size = 0.02;
  ExpectInvalidNaming(settings, "loop.step_size");
  settings = {};
  settings.sup_reference_rate = -1.0;
  ExpectInvalidNaming(settings, "sup_reference_rate");
  settings = {};
  settings.u0 = Vector::Zero(2);
  ExpectInvalidNaming(settings, "u0 size");
}

}  // namespace
}  // namespace lookahead
