// NewtonFlowController: Eq. 15 with speed-up against the position example's closed form, the
// k > 1 solve, the gain schedule, the preview, singular dg/du and bad input.

#include "lookahead/control/newton_flow_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "lookahead/analysis/position_example.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/ramp_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/errors.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

using test::V;

PredictorConfig Config(const std::string& method, double horizon) {
  PredictorConfig config;
  config.horizon = horizon;
  config.lookahead.name = "rk4";
  config.lookahead.step_count = 50;
  config.derivative_method = method;
  return config;
}

// u' = alpha (r(t + T) - g) / (dg/du) with g, dg/du from Eqs. 28-29, written independently of
// the block exponential; 1e-12 relative covers the exponential's rounding (a few hundred eps).
TEST(NewtonFlowControllerTest, ScalarRateMatchesPositionExampleClosedForm) {
  const double a = -1.0, ramp_slope = 2.0, T = 0.7, alpha = 5.0, t = 1.2;
  const LtiPlant plant = MakePositionWithDrag(a, ramp_slope);
  Predictor predictor(plant, Config("analytic", T));
  const RampReference reference(V({0.3}), V({0.5}));
  ControllerConfig config;
  config.gain = GainSchedule(alpha);
  NewtonFlowController ahead(predictor, reference, config);
  config.preview = ControllerConfig::ReferencePreview::kCurrent;
  NewtonFlowController current(predictor, reference, config);

  const Vector x = V({0.25, -0.4});
  const Vector u = V({1.1});
  const double g = PositionExamplePrediction(a, T, ramp_slope, x(0), x(1), u(0));
  const double D = PositionExampleInputDerivative(a, T);
  Vector rate(1);
  ahead.InputRate(t, x, u, rate);
  const double expected_ahead = alpha * ((0.3 + 0.5 * (t + T)) - g) / D;
  EXPECT_NEAR(rate(0), expected_ahead, 1e-12 * std::abs(expected_ahead));
  current.InputRate(t, x, u, rate);
  const double expected_current = alpha * ((0.3 + 0.5 * t) - g) / D;
  EXPECT_NEAR(rate(0), expected_current, 1e-12 * std::abs(expected_current));
  EXPECT_DOUBLE_EQ(ahead.PreviewTime(t), t + T);
  EXPECT_EQ(current.PreviewTime(t), t);
}

// k = 2: the rate solves dg/du u' = alpha (r(t + T) - g). The residual of a partial-pivot LU
// solve is a small multiple of eps cond(dg/du) |u'|; 1e-12 relative for this well-conditioned
// random plant (its rcond is checked > 1e-3 below).
TEST(NewtonFlowControllerTest, TwoInputRateSolvesTheNewtonSystem) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 3u);
  Predictor predictor(plant, Config("analytic", 1.5));
  const SinusoidReference reference(V({1.0, -0.5}), V({0.3, 0.2}), 2.0);
  ControllerConfig config;
  config.gain = GainSchedule(3.0);
  NewtonFlowController controller(predictor, reference, config);
  const Vector x = V({0.1, 0.2, -0.3, 0.4});
  const Vector u = V({0.5, -0.6});
  const double t = 0.8;
  Vector rate(2);
  controller.InputRate(t, x, u, rate);
  EXPECT_GT(controller.last_reciprocal_condition(), 1e-3);
  const Prediction p = predictor.Predict(t, x, u);
  Vector r(2);
  reference.Value(t + 1.5, r);
  const Vector rhs = 3.0 * (r - p.g);
  EXPECT_LT(test::RelativeError(p.dg_du * rate, rhs), 1e-12);
}

TEST(NewtonFlowControllerTest, RampedGainScalesTheRate) {
  const InvertedPendulumPlant plant;
  Predictor predictor(plant, Config("integrator", 2.0));
  const ConstantReference reference(V({M_PI / 6.0}));
  ControllerConfig unit;
  NewtonFlowController base(predictor, reference, unit);
  ControllerConfig ramped;
  ramped.gain = GainSchedule::Ramp(1.0, 9.0, 4.0);
  NewtonFlowController scheduled(predictor, reference, ramped);
  const Vector x = V({0.1, 0.0});
  const Vector u = V({0.0});
  Vector r1(1), r2(1);
  base.InputRate(1.0, x, u, r1);
  scheduled.InputRate(1.0, x, u, r2);
  // alpha(1) = 1 + 8 / 4 = 3: one multiplication apart.
  EXPECT_NEAR(r2(0), 3.0 * r1(0), 4.0 * std::numeric_limits<double>::epsilon() * std::abs(r2(0)));
}

TEST(NewtonFlowControllerTest, SingularJacobianIsAProjectErrorWithTimeAndCondition) {
  // Two equal input columns: dx/du has equal columns, dg/du = C dx/du is singular.
  Matrix B(2, 2);
  B << 1.0, 1.0, 0.5, 0.5;
  const LtiPlant plant(-Matrix::Identity(2, 2), B, Matrix::Identity(2, 2), "equal-columns");
  Predictor predictor(plant, Config("integrator", 1.0));
  const ConstantReference reference(V({1.0, 2.0}));
  NewtonFlowController controller(predictor, reference);
  Vector rate(2);
  try {
    controller.InputRate(2.5, V({0.0, 0.0}), V({0.0, 0.0}), rate);
    ADD_FAILURE() << "no throw";
  } catch (const SingularJacobianError& error) {
    EXPECT_EQ(error.time(), 2.5);
    EXPECT_FALSE(error.reciprocal_condition() >= 1e-12) << error.reciprocal_condition();
    const std::string message = error.what();
    EXPECT_NE(message.find("t = 2.5"), std::string::npos) << message;
    EXPECT_NE(message.find("reciprocal condition number"), std::string::npos) << message;
  }
  // Scalar: B = 0 makes dg/du = 0.
  const LtiPlant deaf(-Matrix::Identity(1, 1), Matrix::Zero(1, 1), Matrix::Identity(1, 1),
                      "deaf");
  Predictor deaf_predictor(deaf, Config("analytic", 1.0));
  const ConstantReference scalar_reference(V({1.0}));
  NewtonFlowController deaf_controller(deaf_predictor, scalar_reference);
  Vector scalar_rate(1);
  EXPECT_THROW(deaf_controller.InputRate(0.0, V({0.0}), V({0.0}), scalar_rate),
               SingularJacobianError);
}

TEST(NewtonFlowControllerTest, RejectsReferenceOfWrongDimension) {
  const InvertedPendulumPlant plant;
  Predictor predictor(plant, Config("integrator", 1.0));
  const ConstantReference reference(V({1.0, 2.0}));
  try {
    NewtonFlowController controller(predictor, reference);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("reference dimension"), std::string::npos)
        << error.what();
  }
  const ConstantReference good(V({1.0}));
  ControllerConfig config;
  config.min_reciprocal_condition = -1.0;
  EXPECT_THROW(NewtonFlowController(predictor, good, config), std::invalid_argument);
}

TEST(NewtonFlowControllerTest, ParsesReferencePreview) {
  EXPECT_EQ(ParseReferencePreview("t+T"), ControllerConfig::ReferencePreview::kAhead);
  EXPECT_EQ(ParseReferencePreview("t"), ControllerConfig::ReferencePreview::kCurrent);
  EXPECT_EQ(ReferencePreviewName(ParseReferencePreview("t+T")), "t+T");
  EXPECT_THROW(ParseReferencePreview("ahead"), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
