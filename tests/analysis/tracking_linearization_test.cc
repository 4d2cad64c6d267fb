// The loop's linearisation along a run (TrackingLinearization) against central differences of
// the whole loop map (the toolkit's controller, predictor and loop integrator) off the rest
// point, on an expression plant the toolkit does not ship.

#include "lookahead/analysis/tracking_linearization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "lookahead/analysis/discrete_step_jacobian.h"
#include "lookahead/control/input_limits.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/expression/expression_plant.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_system.h"
#include "lookahead/systems/finite_difference_jacobian.h"
#include "test_utilities/expect_invalid_argument.h"

namespace lookahead {
namespace {

// A forced oscillator with products of states and input and a nonlinear output.
std::shared_ptr<const Plant> OscillatorPlant() {
  ExpressionPlantSpec spec;
  spec.name = "oscillator-with-products";
  spec.states = {"x1", "x2"};
  spec.inputs = {"u1"};
  spec.parameters = {{"c", 0.3}};
  spec.f = {"x2", "-x1 - 0.5*x1^3 + c*sin(x2)*x1 - 0.2*x2 + u1*(1 + 0.2*x1^2)"};
  spec.h = {"x1 + 0.1*x1*x2"};
  return std::make_shared<const ExpressionPlant>(spec);
}

ClosedLoopCase OscillatorCase(const std::string& lookahead) {
  ClosedLoopCase c;
  c.label = "oscillator " + lookahead;
  c.plant = OscillatorPlant();
  c.reference = std::make_shared<const SinusoidReference>(Vector::Constant(1, 0.4),
                                                          Vector::Constant(1, 0.3), 1.3);
  c.predictor.horizon = 0.4;
  c.controller.gain = GainSchedule(3.0);
  c.predictor.lookahead.name = lookahead;
  c.predictor.lookahead.step_count = 25;
  c.simulation.loop.step_size = 0.05;
  c.simulation.output_step = 0.05;
  c.simulation.t_final = 1.0;
  c.error_window = {0.0, 1.0};
  return c;
}

// A point off the rest point: e = r - g is of order 1, so dG_u/dz matters.
const Vector& OffRestPoint() {
  static const Vector z = (Vector(3) << 0.3, -0.6, 0.9).finished();
  return z;
}

// The differences' accuracy: the loop maps are exact to rounding, so central differences
// are good to about eps^(2/3) (F) or (relative step)^2 and eps / step (one loop step).
constexpr double kTolerance = 1e-7;

double RelativeMaxError(const Matrix& actual, const Matrix& expected) {
  return (actual - expected).cwiseAbs().maxCoeff() / std::max(1.0, expected.cwiseAbs().maxCoeff());
}

// F(t, .) of the toolkit's controller and its central-difference Jacobian.
struct DifferencedRate {
  Vector rate;
  Matrix jacobian;
  Matrix at_rest_formula;  // [[f_x, f_u], [-alpha G_u^{-1} G_z]]: the second derivatives dropped
};

DifferencedRate DifferenceRate(const ClosedLoopCase& c, double t, const Vector& z) {
  Predictor predictor(*c.plant, c.predictor);
  NewtonFlowController controller(predictor, *c.reference, c.controller);
  const ClosedLoopSystem system(controller, *c.plant);
  const Vector none(0);
  DifferencedRate out{Vector(3), Matrix(3, 3), Matrix(3, 3)};
  system.Dynamics(t, z, none, out.rate);
  CentralDifferenceJacobian(
      [&](const VectorConstRef& point, VectorRef rate) { system.Dynamics(t, point, none, rate); },
      z, 3, out.jacobian);
  const Prediction& prediction = predictor.Predict(t, z.head(2), z.tail(1), true);
  Matrix gz(1, 3);
  gz << prediction.dg_dx, prediction.dg_du;
  out.at_rest_formula.topRows(2) = out.jacobian.topRows(2);
  out.at_rest_formula.bottomRows(1) = -3.0 * gz / prediction.dg_du(0, 0);
  return out;
}

TEST(TrackingLinearization, ContinuousJacobianMatchesDifferencesOfTheLoop) {
  for (const std::string lookahead : {"euler", "rk4", "odeint-rk4"}) {
    const ClosedLoopCase c = OscillatorCase(lookahead);
    TrackingLinearization linearization(c);
    EXPECT_EQ(linearization.exact_second_derivatives(), lookahead != "odeint-rk4");
    const double t = 0.35;
    Vector rate(3);
    Matrix jacobian(3, 3);
    linearization.Rate(t, OffRestPoint(), rate, jacobian);
    const DifferencedRate expected = DifferenceRate(c, t, OffRestPoint());
    EXPECT_LT((rate - expected.rate).cwiseAbs().maxCoeff(), 1e-12) << lookahead;
    EXPECT_LT(RelativeMaxError(jacobian, expected.jacobian), kTolerance) << lookahead;
    // The second derivatives of g are what makes the difference off the rest point.
    EXPECT_GT(RelativeMaxError(expected.at_rest_formula, expected.jacobian), 1e3 * kTolerance)
        << lookahead;
  }
}

TEST(TrackingLinearization, EulerAndRk4LoopStepsMatchDifferencesOfTheStep) {
  for (const std::string loop : {"euler", "rk4"}) {
    ClosedLoopCase c = OscillatorCase("rk4");
    c.simulation.loop.name = loop;
    TrackingLinearization linearization(c);
    EXPECT_FALSE(linearization.sampled());
    EXPECT_DOUBLE_EQ(linearization.step(), 0.05);
    const double t = 0.2;
    Vector z_next(3);
    Matrix jacobian(3, 3);
    linearization.Step(t, OffRestPoint(), z_next, jacobian);
    const Matrix expected = LoopStepJacobianByFiniteDifference(c, t, OffRestPoint(), 1e-5);
    const Matrix identity = Matrix::Identity(3, 3);
    EXPECT_LT(RelativeMaxError(jacobian - identity, expected - identity), kTolerance) << loop;
    // z_next is one step of the loop integrator on the toolkit's closed loop.
    Predictor predictor(*c.plant, c.predictor);
    NewtonFlowController controller(predictor, *c.reference, c.controller);
    const ClosedLoopSystem system(controller, *c.plant);
    Vector z = OffRestPoint();
    MakeIntegrator(c.simulation.loop)->Advance(system, t, t + 0.05, Vector(0), z);
    EXPECT_LT((z_next - z).cwiseAbs().maxCoeff(), 1e-13) << loop;
  }
}

TEST(TrackingLinearization, SampledDataStepMatchesDifferencesOfOneSample) {
  for (const std::string lookahead : {"euler", "odeint-rk4"}) {
    ClosedLoopCase c = OscillatorCase(lookahead);
    c.simulation.sample_period = 0.1;
    c.simulation.output_step = 0.1;
    c.simulation.loop.name = "rk4";
    c.simulation.loop.step_size = 0.02;
    TrackingLinearization linearization(c);
    EXPECT_TRUE(linearization.sampled());
    EXPECT_DOUBLE_EQ(linearization.step(), 0.1);
    Vector z_next(3);
    Matrix jacobian(3, 3);
    linearization.Step(0.3, OffRestPoint(), z_next, jacobian);
    const Matrix expected = LoopStepJacobianByFiniteDifference(c, 0.3, OffRestPoint(), 1e-5);
    const Matrix identity = Matrix::Identity(3, 3);
    EXPECT_LT(RelativeMaxError(jacobian - identity, expected - identity), kTolerance)
        << lookahead;
  }
}

TEST(TrackingLinearization, VariantsWithoutALinearisationAreRefusedByName) {
  ClosedLoopCase c = OscillatorCase("euler");
  c.controller.law = ControlLaw::kFeedforward;
  test::ExpectInvalidArgument([&] { TrackingLinearization{c}; }, "law = feedforward");
  c = OscillatorCase("euler");
  c.controller.input_limits = SymmetricBox(Vector::Constant(1, 5.0));
  test::ExpectInvalidArgument([&] { TrackingLinearization{c}; }, "input_limits");
  c = OscillatorCase("euler");
  c.simulation.loop.name = "cvodes-bdf";
  c.simulation.loop.step_size.reset();
  TrackingLinearization adaptive(c);
  Vector z_next(3);
  Matrix jacobian(3, 3);
  test::ExpectInvalidArgument([&] { adaptive.Step(0.0, OffRestPoint(), z_next, jacobian); },
                              "loop");
}

}  // namespace
}  // namespace lookahead
