// NewtonStepConfig: names and settings, and the three Newton directions of the controller
// against their known answers: damped least squares and the pseudo-inverse equal the LU solve
// on a well-conditioned dg/du (to O(lambda^2 / s_min^2) and to rounding), and keep a run going
// through a singular dg/du where the LU solve stops it.

#include "lookahead/control/newton_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "lookahead/control/constant_reference.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/numeric_constants.h"
#include "test_utilities/singular_values.h"

namespace lookahead {
namespace {

using test::kEps;

TEST(NewtonStepTest, NamesRoundTripAndUnknownOnesAreRefused) {
  for (const char* name : {"lu", "damped", "pinv"}) {
    EXPECT_EQ(NewtonStepMethodName(ParseNewtonStepMethod(name)), name);
  }
  EXPECT_THROW(ParseNewtonStepMethod("svd"), std::invalid_argument);
}

TEST(NewtonStepTest, SettingsOfAnotherMethodOrOutOfRangeAreRefusedByName) {
  NewtonStepConfig config;
  config.damping = 1e-3;  // with lu
  try {
    ValidateNewtonStepConfig(config);
    FAIL() << "damping with lu accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("damping"), std::string::npos);
  }
  config.method = NewtonStepConfig::Method::kDamped;
  EXPECT_NO_THROW(ValidateNewtonStepConfig(config));
  config.damping = 0.0;
  EXPECT_THROW(ValidateNewtonStepConfig(config), std::invalid_argument);
  config = {};
  config.method = NewtonStepConfig::Method::kDamped;
  config.singular_value_cutoff = 1e-6;  // with damped
  EXPECT_THROW(ValidateNewtonStepConfig(config), std::invalid_argument);
  config.method = NewtonStepConfig::Method::kPseudoInverse;
  EXPECT_NO_THROW(ValidateNewtonStepConfig(config));
  for (double bad : {0.0, 1.0, -1e-3, std::nan("")}) {
    config.singular_value_cutoff = bad;
    EXPECT_THROW(ValidateNewtonStepConfig(config), std::invalid_argument) << bad;
  }
}

// x' = A x + u, y = x with two inputs: dg/du = int_0^T e^{As} ds, well conditioned.
std::shared_ptr<const LtiPlant> TwoInputPlant() {
  Matrix A(2, 2), B = Matrix::Identity(2, 2), C = Matrix::Identity(2, 2);
  A << -1.0, 0.5, 0.0, -2.0;
  return std::make_shared<const LtiPlant>(A, B, C);
}

Vector RateWith(const Plant& plant, NewtonStepConfig newton, const Vector& x, const Vector& u,
                Matrix* dg_du = nullptr) {
  PredictorConfig predictor_config;
  predictor_config.horizon = 0.8;
  predictor_config.derivative_method = "analytic";
  Predictor predictor(plant, predictor_config);
  const ConstantReference reference((Vector(2) << 1.0, -0.5).finished());
  ControllerConfig config;
  config.gain = GainSchedule(2.0);
  config.newton = newton;
  NewtonFlowController controller(predictor, reference, config);
  Vector rate(2);
  controller.InputRate(0.3, x, u, rate);
  if (dg_du) *dg_du = predictor.Predict(0.3, x, u).dg_du;
  return rate;
}

TEST(NewtonStepTest, DampedAndPseudoInverseEqualLuOnAWellConditionedJacobian) {
  const auto plant = TwoInputPlant();
  const Vector x = (Vector(2) << 0.2, -0.1).finished();
  const Vector u = (Vector(2) << 0.05, 0.3).finished();
  Matrix dg_du;
  const Vector lu = RateWith(*plant, {}, x, u, &dg_du);
  const Vector singular_values = test::SingularValues(dg_du);
  const double s_min = singular_values.minCoeff();
  const double condition = singular_values.maxCoeff() / s_min;

  NewtonStepConfig damped;
  damped.method = NewtonStepConfig::Method::kDamped;
  damped.damping = 1e-4;
  // s / (s^2 + lambda^2) = (1 / s) (1 - lambda^2 / s^2 + ...): relative change <= lambda^2 /
  // s_min^2, doubled for the rounding of both solves.
  const double damped_tolerance = 2.0 * (1e-4 / s_min) * (1e-4 / s_min) * lu.norm();
  EXPECT_LE((RateWith(*plant, damped, x, u) - lu).norm(), damped_tolerance);
  EXPECT_GT((RateWith(*plant, damped, x, u) - lu).norm(), 0.0);  // damping does act

  NewtonStepConfig pinv;
  pinv.method = NewtonStepConfig::Method::kPseudoInverse;
  // No singular value is cut: both are exact solves, equal to rounding (100 eps cond).
  EXPECT_LE((RateWith(*plant, pinv, x, u) - lu).norm(), 100.0 * kEps * condition * lu.norm());
}

// The paper's pendulum-sine tracking case (T = 0.2, alpha = 8, 10 s): with k = 1 the
// pseudo-inverse divides by |dg/du| and multiplies by the signs, equal to the LU's division to
// a rounding per step, which this stable loop does not amplify beyond 1e-9.
TEST(NewtonStepTest, PseudoInverseRunEqualsTheLuRunOfAStableCase) {
  ClosedLoopCase c;
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(Vector::Constant(1, 0.5236),
                                                          Vector::Constant(1, 0.3927), 1.0);
  c.predictor.horizon = 0.2;
  c.controller.gain = GainSchedule(8.0);
  const ClosedLoopCaseRun lu = RunClosedLoopCase(c);
  c.controller.newton.method = NewtonStepConfig::Method::kPseudoInverse;
  const ClosedLoopCaseRun pinv = RunClosedLoopCase(c);
  ASSERT_FALSE(lu.metrics.diverged);
  ASSERT_FALSE(pinv.metrics.diverged);
  EXPECT_LE((lu.result.states - pinv.result.states).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(lu.metrics.min_reciprocal_condition, 1.0);  // k = 1: LU's estimate is 1
}

// x1' = u1 + u2, x2' = -x2, y = x: dg/du = [[T, T], [0, 0]] (T = 1) is singular everywhere,
// but the target (1, 0) is reachable (x2 decays by itself).
ClosedLoopCase SingularCase(NewtonStepConfig::Method method) {
  Matrix A(2, 2), B(2, 2), C = Matrix::Identity(2, 2);
  A << 0.0, 0.0, 0.0, -1.0;
  B << 1.0, 1.0, 0.0, 0.0;
  ClosedLoopCase c;
  c.plant = std::make_shared<const LtiPlant>(A, B, C);
  c.reference = std::make_shared<const ConstantReference>((Vector(2) << 1.0, 0.0).finished());
  c.predictor.horizon = 1.0;
  c.predictor.derivative_method = "analytic";
  c.controller.newton.method = method;
  c.x0 = (Vector(2) << 0.0, 0.5).finished();
  return c;  // alpha = 1, Euler loop dt = 0.01, 10 s
}

// The known answer: G = s u v^T with s = sqrt(2), u = (1, 0), v = (1, 1) / sqrt(2), so both
// regularised directions are kappa e1 (1, 1) / 2 with kappa = 1 (pseudo-inverse) or
// s^2 / (s^2 + lambda^2) (damped); with w = u1 + u2 and e1 = 1 - x1 - w (g1 = x1 + T w) the
// Euler loop is x1 <- x1 + h w, w <- w + h kappa (1 - x1 - w), and x2 <- (1 - h) x2.
TEST(NewtonStepTest, SingularJacobianStopsLuButNotDampedOrPseudoInverse) {
  const ClosedLoopCaseRun lu = RunClosedLoopCase(SingularCase(NewtonStepConfig::Method::kLu));
  EXPECT_TRUE(lu.metrics.diverged);
  EXPECT_EQ(lu.metrics.divergence_time, 0.0);
  EXPECT_NE(lu.result.divergence_reason.find("Singular"), std::string::npos)
      << lu.result.divergence_reason;

  for (auto method : {NewtonStepConfig::Method::kDamped, NewtonStepConfig::Method::kPseudoInverse}) {
    const ClosedLoopCaseRun run = RunClosedLoopCase(SingularCase(method));
    const std::string name = NewtonStepMethodName(method);
    ASSERT_FALSE(run.metrics.diverged) << name << ": " << run.result.divergence_reason;
    const double lambda = kDefaultDamping;
    const double kappa =
        method == NewtonStepConfig::Method::kDamped ? 2.0 / (2.0 + lambda * lambda) : 1.0;
    const double h = 0.01;
    double x1 = 0.0, w = 0.0, x2 = 0.5;
    for (Eigen::Index n = 0; n < run.result.states.rows(); ++n) {
      // A few roundings per step on O(1) numbers, not amplified by this stable map: 1e-12.
      ASSERT_NEAR(run.result.states(n, 0), x1, 1e-12) << name << " step " << n;
      ASSERT_NEAR(run.result.states(n, 1), x2, 1e-12) << name << " step " << n;
      const double e1 = 1.0 - x1 - w;
      x1 += h * w;
      w += h * kappa * e1;
      x2 *= 1.0 - h;
    }
    EXPECT_NEAR(run.metrics.final_output(0), 1.0, 1e-2) << name;  // e^{-5} of the transient
    // Recorded: dg/du is singular to rounding at every sample.
    EXPECT_LE(run.metrics.min_reciprocal_condition, 1e-12) << name;
    // The minimum-norm direction splits the work equally between the two inputs.
    const Eigen::Index last = run.result.inputs.rows() - 1;
    EXPECT_NEAR(run.result.inputs(last, 0), run.result.inputs(last, 1), 1e-12) << name;
  }
}

}  // namespace
}  // namespace lookahead
