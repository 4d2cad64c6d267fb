// Predictor: the three derivative methods against closed forms and each other, and bad input.

#include "lookahead/prediction/predictor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "lookahead/analysis/case_boundary.h"
#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "lookahead/systems/unicycle_point_ahead_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/discrete_lti_flow.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

PredictorConfig Config(const std::string& method, const std::string& integrator, int steps,
                       double horizon) {
  PredictorConfig config;
  config.horizon = horizon;
  config.lookahead.name = integrator;
  config.lookahead.step_count = steps;
  config.derivative_method = method;
  return config;
}

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(no std::invalid_argument)";
}

TEST(DerivativeMethodTest, ParsesNamesAndRoundTrips) {
  for (const char* name : {"integrator", "finite-difference", "analytic"}) {
    EXPECT_EQ(DerivativeMethodName(ParseDerivativeMethod(name)), name);
  }
  const std::string message = MessageOf([] { ParseDerivativeMethod("exact"); });
  EXPECT_NE(message.find("\"exact\""), std::string::npos) << message;
  EXPECT_NE(message.find("integrator, finite-difference, analytic"), std::string::npos)
      << message;
}

// The analytic method is the closed form of Eq. 28 for the position example (a != 0), an
// expression written independently of the block exponential; agreement to 1e-13 is a few
// hundred eps on values of order 1 (the exponential's own rounding).
TEST(PredictorTest, AnalyticMatchesPositionExampleClosedForm) {
  const double a = -1.0;
  const double ramp = 2.0;
  const double T = 0.7;
  const LtiPlant plant = MakePositionWithDrag(a, ramp);
  Predictor predictor(plant, Config("analytic", "rk4", 100, T));
  const Vector x = (Vector(2) << 0.3, -1.2).finished();
  const Vector u = (Vector(1) << 0.8).finished();
  const Prediction& p = predictor.Predict(0.0, x, u);
  EXPECT_NEAR(p.g(0), PositionExamplePrediction(a, T, ramp, x(0), x(1), u(0)), 1e-13);
  EXPECT_NEAR(p.dg_du(0, 0), PositionExampleInputDerivative(a, T), 1e-13);
  // dg/dx = C e^{AT} = [1, (e^{aT} - 1) / a] for this plant.
  EXPECT_NEAR(p.dg_dx(0, 0), 1.0, 1e-13);
  EXPECT_NEAR(p.dg_dx(0, 1), (std::exp(a * T) - 1.0) / a, 1e-13);
  EXPECT_EQ(predictor.lookahead_statistics().calls, 0);
}

// The integrator method with RK4 returns the exact derivative of the RK4 map, which for an LTI
// plant is the discrete propagator R(hM)^N (test utility, computed by matrix powers). Agreement
// to 1e-12 relative: both are sums of ~N rounding errors on order-1 quantities.
TEST(PredictorTest, IntegratorMethodIsTheDiscreteRk4Map) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 7u);
  const double T = 1.3;
  const int steps = 20;
  Predictor predictor(plant, Config("integrator", "rk4", steps, T));
  const Vector x = (Vector(4) << 0.4, -0.1, 0.9, 0.2).finished();
  const Vector u = (Vector(2) << -0.5, 1.1).finished();
  const Prediction& p = predictor.Predict(2.0, x, u);
  const Matrix P = test::DiscreteLtiPropagator(plant, T, steps, 4);
  const Vector w = (Vector(7) << x, u, 1.0).finished();
  const Vector g = plant.C() * (P.topRows(4) * w);
  EXPECT_LT(test::RelativeError(p.g, g), 1e-12);
  EXPECT_LT(test::RelativeError(p.dg_du, plant.C() * P.block(0, 4, 4, 2)), 1e-12);
  EXPECT_LT(test::RelativeError(p.dg_dx, plant.C() * P.topLeftCorner(4, 4)), 1e-12);
  EXPECT_EQ(predictor.lookahead_statistics().calls, 1);
  EXPECT_EQ(predictor.lookahead_statistics().steps, steps);
}

// RK4 with 1000 steps over T = 1.3 on eigenvalues of modulus <= ~3: the global error is about
// T (|lambda| h)^4 / 120 ~ 1e-12 relative, so the integrator and analytic methods agree to 1e-10.
TEST(PredictorTest, IntegratorAndAnalyticAgreeOnLti) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 11u);
  const double T = 1.3;
  Predictor integrator(plant, Config("integrator", "rk4", 1000, T));
  Predictor analytic(plant, Config("analytic", "rk4", 1000, T));
  const Vector x = (Vector(4) << 1.0, 0.5, -0.3, 0.2).finished();
  const Vector u = (Vector(2) << 0.7, -0.4).finished();
  const Prediction a = integrator.Predict(0.5, x, u);
  const Prediction b = analytic.Predict(0.5, x, u);
  EXPECT_LT(test::RelativeError(a.g, b.g), 1e-10);
  EXPECT_LT(test::RelativeError(a.dg_du, b.dg_du), 1e-10);
  EXPECT_LT(test::RelativeError(a.dg_dx, b.dg_dx), 1e-10);
}

// Finite differences of the same discrete map the integrator method differentiates exactly:
// the difference is the central-difference error, about eps^(2/3) ~ 4e-11 relative to the
// scale of g; 1e-7 leaves room for the curvature of the pendulum's flow.
TEST(PredictorTest, FiniteDifferenceMatchesIntegratorOnPendulum) {
  const InvertedPendulumPlant plant;
  const double T = 2.0;
  Predictor integrator(plant, Config("integrator", "rk4", 200, T));
  Predictor finite(plant, Config("finite-difference", "rk4", 200, T));
  const Vector x = (Vector(2) << 0.4, -0.2).finished();
  const Vector u = (Vector(1) << 0.1).finished();
  const Prediction a = integrator.Predict(1.0, x, u);
  const Prediction b = finite.Predict(1.0, x, u);
  EXPECT_EQ(a.g, b.g);  // both one Advance of the same scheme from the same state
  EXPECT_LT(test::RelativeError(b.dg_du, a.dg_du), 1e-7);
  EXPECT_LT(test::RelativeError(b.dg_dx, a.dg_dx), 1e-7);
  // 1 + 2k + 2n lookaheads.
  EXPECT_EQ(finite.lookahead_statistics().calls, 1 + 2 * 1 + 2 * 2);
  // Without the state Jacobian: 1 + 2k lookaheads and a NaN dg/dx.
  finite.ResetLookaheadStatistics();
  const Prediction& c = finite.Predict(1.0, x, u, /*with_state_jacobian=*/false);
  EXPECT_EQ(finite.lookahead_statistics().calls, 3);
  EXPECT_TRUE(c.dg_dx.array().isNaN().all());
  EXPECT_LT(test::RelativeError(c.dg_du, a.dg_du), 1e-7);
}

// The lookahead runs over [t, t + T]: a time-dependent system (the plant here ignores t, so
// check through the returned g being independent of t for an autonomous plant, to rounding).
TEST(PredictorTest, AutonomousPlantPredictionIndependentOfTime) {
  const InvertedPendulumPlant plant;
  Predictor predictor(plant, Config("integrator", "euler", 100, 0.8));
  const Vector x = (Vector(2) << 0.2, 0.1).finished();
  const Vector u = (Vector(1) << -0.3).finished();
  const Vector g0 = predictor.Predict(0.0, x, u).g;
  const Vector g1 = predictor.Predict(3.0, x, u).g;
  // Step sizes (t + T - t) / 100 differ by rounding of t + T only: 1e-14 on g ~ 1.
  EXPECT_NEAR(g0(0), g1(0), 1e-14);
}

// Regression: a lookahead step size h over [t, t + T] at large t must take T / h steps, not one
// more sliver step caused by the rounding of (t + T) - t (about eps t, above the grid's slack).
// A bare FixedStepGrid over [255.09, 256.09] with h = 0.01 has 101 steps.
TEST(PredictorTest, StepSizeLookaheadTakesTheSameStepsAtLargeTimes) {
  const InvertedPendulumPlant plant;
  PredictorConfig config;
  config.horizon = 1.0;
  config.lookahead.name = "euler";
  config.lookahead.step_size = 0.01;
  Predictor predictor(plant, config);
  const Vector x = (Vector(2) << 0.2, 0.1).finished();
  const Vector u = (Vector(1) << -0.3).finished();
  for (double t : {0.0, 0.37, 30.01, 255.08, 255.09}) {
    predictor.ResetLookaheadStatistics();
    predictor.Predict(t, x, u);
    EXPECT_EQ(predictor.lookahead_statistics().steps, 100) << "t = " << t;
  }
}

TEST(PredictorTest, RejectsBadConfigurations) {
  const InvertedPendulumPlant pendulum;
  for (double horizon : {0.0, -1.0, std::nan("")}) {
    const std::string message =
        MessageOf([&] { Predictor(pendulum, Config("integrator", "rk4", 10, horizon)); });
    EXPECT_NE(message.find("horizon"), std::string::npos) << message;
  }
  const std::string analytic =
      MessageOf([&] { Predictor(pendulum, Config("analytic", "rk4", 10, 1.0)); });
  EXPECT_NE(analytic.find("derivative_method = analytic"), std::string::npos) << analytic;
  EXPECT_NE(analytic.find("LTI"), std::string::npos) << analytic;
  EXPECT_NE(analytic.find("inverted-pendulum"), std::string::npos) << analytic;
  const std::string bad_integrator =
      MessageOf([&] { Predictor(pendulum, Config("integrator", "heun", 10, 1.0)); });
  EXPECT_NE(bad_integrator.find("heun"), std::string::npos) << bad_integrator;
  const std::string bad_method =
      MessageOf([&] { Predictor(pendulum, Config("adjoint", "rk4", 10, 1.0)); });
  EXPECT_NE(bad_method.find("adjoint"), std::string::npos) << bad_method;
  // p = 2 outputs, k = 1 input: dg/du is not square.
  const LtiPlant tall(Matrix::Identity(2, 2) * -1.0, Matrix::Ones(2, 1), Matrix::Identity(2, 2));
  const std::string not_square =
      MessageOf([&] { Predictor(tall, Config("integrator", "rk4", 10, 1.0)); });
  EXPECT_NE(not_square.find("output dimension"), std::string::npos) << not_square;
}

// A fixed lookahead step longer than T was silently one step of T.
TEST(PredictorTest, LookaheadStepLongerThanTheHorizonIsRefused) {
  const InvertedPendulumPlant pendulum;
  PredictorConfig config;
  config.horizon = 0.1;
  config.lookahead.name = "euler";
  config.lookahead.step_size = 0.5;
  const std::string message = MessageOf([&] { Predictor(pendulum, config); });
  EXPECT_NE(message.find("lookahead.step_size = 0.5; must be <= horizon = 0.1"),
            std::string::npos)
      << message;
  config.lookahead.step_size = 0.1;
  EXPECT_NO_THROW(Predictor(pendulum, config));
}

// The finite-difference step is a setting, and it is the step used: on the
// pendulum with an Euler lookahead (g exact to rounding) the central difference with step r
// is the quotient of two predictions at u +- r max(1, |u|), and its truncation error grows
// like r^2 (r = 1e-2 is far worse than the default cbrt(eps)). The setting is refused where
// it would not be read.
TEST(PredictorTest, FiniteDifferenceStepIsASettingAndIsTheStepUsed) {
  const InvertedPendulumPlant pendulum(1.0, 0.2);
  const Vector x = (Vector(2) << 0.3, -0.2).finished();
  const Vector u = Vector::Constant(1, 0.7);
  Predictor exact(pendulum, Config("integrator", "euler", 50, 0.8));
  const double dg_du = exact.Predict(0.0, x, u).dg_du(0, 0);
  PredictorConfig config = Config("finite-difference", "euler", 50, 0.8);
  Predictor default_step(pendulum, config);
  const double default_error = std::abs(default_step.Predict(0.0, x, u).dg_du(0, 0) - dg_du);
  config.finite_difference_step = 1e-2;
  Predictor large_step(pendulum, config);
  const double large = large_step.Predict(0.0, x, u).dg_du(0, 0);
  EXPECT_GT(std::abs(large - dg_du), 100.0 * default_error);
  // By hand: h = 1e-2 max(1, 0.7) = 1e-2; the quotient of the stored perturbed inputs.
  const Vector plus = u.array() + 1e-2;
  const Vector minus = u.array() - 1e-2;
  const double g_plus = exact.Predict(0.0, x, plus).g(0);
  const double g_minus = exact.Predict(0.0, x, minus).g(0);
  // The same two Euler lookaheads, with or without the sensitivity columns: rounding only.
  EXPECT_NEAR(large, (g_plus - g_minus) / (plus(0) - minus(0)), 1e-12);

  config.finite_difference_step = -1.0;
  EXPECT_NE(MessageOf([&] { Predictor(pendulum, config); }).find("finite_difference_step = -1"),
            std::string::npos);
  config.finite_difference_step = 1e-3;
  config.derivative_method = "integrator";
  EXPECT_NE(MessageOf([&] { Predictor(pendulum, config); })
                .find("finite_difference_step = 0.001; must be unset with derivative_method"),
            std::string::npos);
}

TEST(PredictorTest, RejectsWrongSizes) {
  const InvertedPendulumPlant plant;
  Predictor predictor(plant, Config("integrator", "rk4", 10, 1.0));
  const Vector x3 = Vector::Zero(3);
  const Vector u1 = Vector::Zero(1);
  const std::string message = MessageOf([&] { predictor.Predict(0.0, x3, u1); });
  EXPECT_NE(message.find("x"), std::string::npos) << message;
  EXPECT_THROW(predictor.Predict(0.0, Vector::Zero(2), Vector::Zero(2)), std::invalid_argument);
}

// reference-mp needs the plant's extended-precision model: a plant written for double only is
// refused when the predictor is built (naming the setting and the plant), not at the first
// prediction; a plant with a model is taken.
TEST(PredictorTest, RefusesReferenceMpForAPlantWithoutAnExtendedPrecisionModel) {
  PredictorConfig config = Config("integrator", "reference-mp", 1, 0.5);
  config.lookahead.step_count.reset();
  config.lookahead.rtol = config.lookahead.atol = 1e-20;
  const UnicyclePointAheadPlant double_only;
  const std::string message = MessageOf([&] { Predictor predictor(double_only, config); });
  EXPECT_NE(message.find("lookahead.name = \"reference-mp\""), std::string::npos) << message;
  EXPECT_NE(message.find(double_only.name()), std::string::npos) << message;
  const InvertedPendulumPlant with_model;
  EXPECT_NO_THROW(Predictor(with_model, config));
}

// One default lookahead everywhere a lookahead is defaulted: the paper's Euler with 100 steps,
// in the integrator's and the predictor's configs as in the tracking case and the boundary spec.
TEST(PredictorTest, EveryDefaultLookaheadIsThePapers) {
  const IntegratorConfig paper = ClosedLoopCase::PaperLookaheadIntegratorConfig();
  EXPECT_EQ(paper.name, "euler");
  EXPECT_EQ(paper.step_count.value_or(100), 100);
  for (const IntegratorConfig& config :
       {IntegratorConfig{}, PredictorConfig{}.lookahead, ClosedLoopCase{}.predictor.lookahead,
        CaseBoundarySpec{}.lookahead.integrator, LookaheadSettings{}.integrator}) {
    EXPECT_EQ(config.name, paper.name);
    EXPECT_EQ(config.step_count.value_or(100), paper.step_count.value_or(100));
    EXPECT_FALSE(config.step_size.has_value());
  }
}

}  // namespace
}  // namespace lookahead
