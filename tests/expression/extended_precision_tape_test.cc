// Expression plants in extended precision (ExpressionPlant::extended_precision_model(), the
// tape in cpp_bin_float_50): the expression pendulum under reference-mp against the compiled
// InvertedPendulumPlant's model, a 3-state expression LTI plant against the extended-precision
// closed form (both to 1e-30), constants of the text exact to 1e-40, parameters as the doubles
// given, either evaluator, and two threads on one model.
#include <boost/math/constants/constants.hpp>
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "lookahead/core/extended_precision.h"
#include "lookahead/expression/expression_plant.h"
#include "lookahead/integrators/extended_precision_flow.h"
#include "lookahead/systems/extended_precision_model.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/expression_pendulum_spec.h"
#include "test_utilities/extended_lti_closed_form.h"

namespace lookahead {
namespace {

// Tolerance of the runs checked to 1e-30, as in reference_mp_integrator_test.cc: a controlled
// run's global error is a modest multiple of its tolerance (local errors add up with the
// flow's growth over the horizon), so 1e-33 leaves a factor ~30 below 1e-30.
ReferenceMpIntegrator::Options TightOptions() {
  ReferenceMpIntegrator::Options options;
  options.rtol = 1e-33;
  options.atol = 1e-33;
  return options;
}

using test::PendulumSpec;

std::shared_ptr<const ExtendedPrecisionModel> ModelOf(const Plant& plant) {
  std::shared_ptr<const ExtendedPrecisionModel> model = plant.extended_precision_model();
  if (!model) ADD_FAILURE() << plant.name() << " has no extended-precision model";
  return model;
}

// g = C x and dg/du = C dx/du of the expression model's reference-mp run against the
// expected model's (or the closed form's) values.
struct ExtendedLookahead {
  ExtendedMatrix g;
  ExtendedMatrix dg_du;
};

ExtendedLookahead RunReferenceMp(const ExtendedPrecisionModel& model, const ExtendedMatrix& C,
                                 const Vector& x0, const Vector& u, double T) {
  const ExtendedPrecisionFlow flow =
      AdvanceReferenceMp(model, 0, ExtendedReal(T), ToExtendedVector(x0), ToExtendedVector(u),
                         FlowSensitivities::kFull, TightOptions())
          .result;
  return {C * flow.x, C * flow.dx_du};
}

TEST(ExtendedPrecisionTapeTest, PendulumUnderReferenceMpEqualsTheCompiledPendulumTo1e30) {
  // The same model (a sin x1 - b x2 + u with the same double a, b) in cpp_bin_float_50 on
  // both sides; their arithmetic order may differ, so not bit for bit: 1e-30 is the required
  // bar, and 1e-33 runs leave a factor ~30 for the two runs' own errors. (The model is the
  // tape's with either evaluator: the next test checks muparser's against the compiled one.)
  const InvertedPendulumPlant compiled(1.0, 0.2);
  const auto expression = MakeExpressionPlant(PendulumSpec(1.0, 0.2));
  const ExtendedMatrix C = ExtendedMatrix::Identity(1, 2);
  const Vector u{{0.4}};
  for (const auto& [T, x0] : {std::pair{0.15, Vector{{0.6235987755982988, 0.2}}},
                              std::pair{1.0, Vector{{-1.1, 0.8}}}}) {
    const ExtendedLookahead actual = RunReferenceMp(*ModelOf(*expression), C, x0, u, T);
    const ExtendedLookahead expected = RunReferenceMp(*ModelOf(compiled), C, x0, u, T);
    EXPECT_LT(ExtendedRelativeDifference(actual.g, expected.g), 1e-30) << "T = " << T;
    EXPECT_LT(ExtendedRelativeDifference(actual.dg_du, expected.dg_du), 1e-30) << "T = " << T;
    EXPECT_GT(ExtendedRelativeDifference(actual.dg_du, ExtendedMatrix::Zero(1, 1)), 0.1);
  }
}

TEST(ExtendedPrecisionTapeTest, PendulumModelEqualsTheCompiledModelToRounding) {
  // f and the Jacobians at random points: the same operations in the same precision, up to
  // the order of a sum (a few units of 5e-51).
  const InvertedPendulumPlant compiled(1.3, 0.25);
  const auto expected_model = ModelOf(compiled);
  std::mt19937 random(20261216u);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  for (int trial = 0; trial < 40; ++trial) {
    const std::string evaluator = trial % 2 == 0 ? "tape" : "muparser";
    const auto expression = MakeExpressionPlant(PendulumSpec(1.3, 0.25, evaluator));
    const auto actual_model = ModelOf(*expression);
    const ExtendedVector x = ToExtendedVector(Vector{{value(random), value(random)}});
    const ExtendedVector u = ToExtendedVector(Vector{{value(random)}});
    ExtendedVector f_expected(2), f_actual(2), y_expected(1), y_actual(1);
    ExtendedMatrix a_expected(2, 2), b_expected(2, 1), a_actual(2, 2), b_actual(2, 1);
    ExtendedMatrix c_expected(1, 2), c_actual(1, 2);
    expected_model->DynamicsAndJacobians(0, x, u, f_expected, a_expected, b_expected);
    actual_model->DynamicsAndJacobians(0, x, u, f_actual, a_actual, b_actual);
    EXPECT_LT(ExtendedRelativeDifference(f_actual, f_expected), 1e-48);
    EXPECT_LT(ExtendedRelativeDifference(a_actual, a_expected), 1e-48);
    EXPECT_LT(ExtendedRelativeDifference(b_actual, b_expected), 1e-48);
    actual_model->Dynamics(0, x, u, f_actual);
    EXPECT_LT(ExtendedRelativeDifference(f_actual, f_expected), 1e-48);
    expected_model->Output(x, y_expected);
    actual_model->Output(x, y_actual);
    EXPECT_TRUE(y_actual == y_expected);
    expected_model->OutputJacobian(x, c_expected);
    actual_model->OutputJacobian(x, c_actual);
    EXPECT_TRUE(c_actual == c_expected);
  }
}

// x' = A x + B u + d, y = C x with 3 states and 2 inputs as text. The numbers written in the
// text are dyadic (exact doubles), the others parameters (doubles): so the LtiPlant built
// from the same doubles is the same model exactly.
ExpressionPlantSpec LtiSpec() {
  ExpressionPlantSpec spec;
  spec.name = "expression-lti";
  spec.states = {"x1", "x2", "x3"};
  spec.inputs = {"u1", "u2"};
  spec.parameters = {{"k", 0.3}, {"c", 1.7}, {"d3", -0.45}};
  spec.f = {"x2 - 0.5*x1 + u1", "x3 - k*x1", "-c*x1 - 1.25*x2 - 0.75*x3 + u2 - 0.25*u1 + d3"};
  spec.h = {"x1", "x1 + 0.5*x3"};
  return spec;
}

LtiPlant LtiOfSpec() {
  Matrix A(3, 3), B(3, 2), C(2, 3);
  Vector d(3);
  A << -0.5, 1.0, 0.0, -0.3, 0.0, 1.0, -1.7, -1.25, -0.75;
  B << 1.0, 0.0, 0.0, 0.0, -0.25, 1.0;
  C << 1.0, 0.0, 0.0, 1.0, 0.0, 0.5;
  d << 0.0, 0.0, -0.45;
  return LtiPlant(A, B, C, d, "lti");
}

TEST(ExtendedPrecisionTapeTest, LtiPlantAsTextMatchesTheExtendedClosedFormTo1e30) {
  const auto expression = MakeExpressionPlant(LtiSpec());
  const LtiPlant lti = LtiOfSpec();
  const ExtendedMatrix C = ToExtendedMatrix(lti.C());
  const double T = 1.5;
  const Vector x0{{0.4, -0.2, 0.9}};
  const Vector u{{-0.3, 0.8}};
  const ExtendedLookahead actual = RunReferenceMp(*ModelOf(*expression), C, x0, u, T);
  const test::ExtendedLtiPrediction exact = test::PredictLtiExtended(lti, x0, u, T);
  EXPECT_LT(ExtendedRelativeDifference(actual.g, exact.g), 1e-30);
  EXPECT_LT(ExtendedRelativeDifference(actual.dg_du, exact.dg_du), 1e-30);
  // The model's output is C x: the same C as the closed form's.
  ExtendedVector y(2);
  const ExtendedVector x = ToExtendedVector(x0);
  ModelOf(*expression)->Output(x, y);
  EXPECT_LT(ExtendedRelativeDifference(y, C * x), 1e-48);
}

TEST(ExtendedPrecisionTapeTest, ConstantsOfTheTextAreExactTo1e40) {
  // A double holds 0.1, 1/3, pi, sqrt(2) and e^0.1 to 1e-17 only; the model must hold them to
  // its 50 digits (1e-40 leaves 10 digits for the rounding of a few operations). Folded
  // constant subexpressions (2*Pi, sqrt(2), 0.1 + 1/3) are computed again in extended precision.
  using boost::math::constants::pi;
  ExpressionPlantSpec spec;
  spec.states = {"x1"};
  spec.inputs = {"u1"};
  spec.parameters = {{"p", 0.1}};
  const std::vector<std::string> constants = {"0.1", "1/3", "Pi", "2*Pi", "sqrt(2)",
                                              "exp(0.1)", "(0.1 + 1/3)", "1.5e-7", "p"};
  const ExtendedReal tenth = ExtendedReal(1) / 10;
  const std::vector<ExtendedReal> exact = {
      tenth, ExtendedReal(1) / 3, pi<ExtendedReal>(), 2 * pi<ExtendedReal>(),
      sqrt(ExtendedReal(2)), exp(tenth), tenth + ExtendedReal(1) / 3,
      ExtendedReal(15) / 100000000,
      ExtendedReal(0.1)};  // a parameter is the double the user gave, not 1/10
  for (std::size_t i = 0; i < constants.size(); ++i) {
    spec.f = {constants[i] + "*x1 + u1"};
    spec.h = {constants[i] + "*x1"};
    for (const std::string evaluator : {"tape", "muparser"}) {
      spec.evaluator = evaluator;
      const auto plant = MakeExpressionPlant(spec);
      const auto model = ModelOf(*plant);
      ExtendedVector x(1), u(1), f(1), y(1);
      ExtendedMatrix dfdx(1, 1), dfdu(1, 1), dhdx(1, 1);
      x[0] = 1;
      u[0] = 0;
      model->DynamicsAndJacobians(0, x, u, f, dfdx, dfdu);
      model->Output(x, y);
      model->OutputJacobian(x, dhdx);
      const auto relative = [&](const ExtendedReal& v) {
        return static_cast<double>(abs(v - exact[i]) / abs(exact[i]));
      };
      EXPECT_LT(relative(f[0]), 1e-40) << constants[i] << " " << evaluator;
      EXPECT_LT(relative(dfdx(0, 0)), 1e-40) << constants[i] << " " << evaluator;
      EXPECT_LT(relative(y[0]), 1e-40) << constants[i] << " " << evaluator;
      EXPECT_LT(relative(dhdx(0, 0)), 1e-40) << constants[i] << " " << evaluator;
      EXPECT_EQ(dfdu(0, 0), 1);
    }
  }
  // The double tape is unchanged: 0.1 in the text is the double 0.1 (the correctly rounded
  // value of 1/10, whatever precision it was read in).
  spec.f = {"0.1*x1 + u1"};
  spec.evaluator = "tape";
  Vector f(1);
  MakeExpressionPlant(spec)->Dynamics(0.0, Vector{{1.0}}, Vector{{0.0}}, f);
  EXPECT_EQ(f[0], 0.1);
}

TEST(ExtendedPrecisionTapeTest, ModelOutlivesThePlant) {
  std::shared_ptr<const ExtendedPrecisionModel> model;
  {
    const auto plant = MakeExpressionPlant(PendulumSpec(1.0, 0.2));
    model = ModelOf(*plant);
  }
  ExtendedVector x(2), u(1), f(2);
  x << ExtendedReal(0.5), ExtendedReal(-0.25);
  u << ExtendedReal(0.125);
  model->Dynamics(0, x, u, f);
  EXPECT_EQ(f[0], x[1]);
  EXPECT_LT(static_cast<double>(abs(f[1] - (sin(x[0]) - ExtendedReal(0.2) * x[1] + u[0]))), 1e-48);
  EXPECT_EQ(model->state_dimension(), 2);
  EXPECT_EQ(model->input_dimension(), 1);
  EXPECT_EQ(model->output_dimension(), 1);
}

TEST(ExtendedPrecisionTapeTest, TwoThreadsOnOneModelGetWhatOneThreadGets) {
  const auto plant = MakeExpressionPlant(LtiSpec());
  const auto model = ModelOf(*plant);
  constexpr int kPoints = 200;
  std::vector<ExtendedVector> points;
  std::mt19937 random(7u);
  std::uniform_real_distribution<double> value(-2.0, 2.0);
  for (int i = 0; i < kPoints; ++i) {
    points.push_back(ToExtendedVector(Vector{{value(random), value(random), value(random)}}));
  }
  const ExtendedVector u = ToExtendedVector(Vector{{0.3, -0.6}});
  const auto evaluate = [&](std::vector<ExtendedMatrix>& out) {
    out.assign(kPoints, ExtendedMatrix());
    ExtendedVector f(3);
    ExtendedMatrix dfdx(3, 3), dfdu(3, 2);
    for (int i = 0; i < kPoints; ++i) {
      model->DynamicsAndJacobians(0, points[static_cast<std::size_t>(i)], u, f, dfdx, dfdu);
      out[static_cast<std::size_t>(i)] = f;
    }
  };
  std::vector<ExtendedMatrix> alone, first, second;
  evaluate(alone);
  std::thread one([&] { evaluate(first); });
  std::thread two([&] { evaluate(second); });
  one.join();
  two.join();
  for (int i = 0; i < kPoints; ++i) {
    const auto at = static_cast<std::size_t>(i);
    EXPECT_TRUE(first[at] == alone[at] && second[at] == alone[at]) << "point " << i;
  }
}

}  // namespace
}  // namespace lookahead
