// Expression plants: exact against the compiled inverted pendulum through every integrator and
// derivative method, symbolic Jacobians against central differences on five models, large
// systems through the integrators' virtual route, and two threads on one plant.
#include "lookahead/expression/expression_plant.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/integrators/integrator_config.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/expression_pendulum_spec.h"
#include "test_utilities/test_names.h"

namespace lookahead {
namespace {

using test::PendulumSpec;

// max |actual - expected| / max |expected| (max-norm relative difference).
double RelativeDifference(const Matrix& actual, const Matrix& expected) {
  const double scale = expected.lpNorm<Eigen::Infinity>();
  return (actual - expected).lpNorm<Eigen::Infinity>() / (scale > 0.0 ? scale : 1.0);
}

TEST(ExpressionPlantTest, DimensionsNameAndPrintedDerivatives) {
  const auto plant = MakeExpressionPlant(PendulumSpec(1.0, 0.2));
  EXPECT_EQ(plant->name(), "expression-pendulum");
  EXPECT_EQ(plant->state_dimension(), 2);
  EXPECT_EQ(plant->input_dimension(), 1);
  EXPECT_EQ(plant->output_dimension(), 1);
  EXPECT_TRUE(plant->has_analytic_jacobians());
  EXPECT_TRUE(plant->has_analytic_output_jacobian());
  const auto& expression = dynamic_cast<const ExpressionPlant&>(*plant);
  const ExpressionPlantDerivatives& d = expression.derivatives();
  ASSERT_EQ(d.dfdx.size(), 2u);
  EXPECT_EQ(d.dfdx[0][0], "0");
  EXPECT_EQ(d.dfdx[0][1], "1");
  EXPECT_NE(d.dfdx[1][0].find("cos(x1)"), std::string::npos) << d.dfdx[1][0];
  EXPECT_EQ(d.dfdx[1][1], "-b");
  EXPECT_EQ(d.dfdu[1][0], "1");
  EXPECT_EQ(d.dhdx[0][0], "1");
  EXPECT_EQ(d.dhdx[0][1], "0");
  EXPECT_EQ(expression.spec().f[1], "a*sin(x1) - b*x2 + u1");
}

class ExpressionPendulumTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ExpressionPendulumTest, FunctionsEqualTheCompiledPlantBitForBit) {
  // Sums are evaluated in the order of their variables (x1 term, x2 term, u1), the order
  // InvertedPendulumPlant writes, and every operation is the same IEEE operation (-b x2 is
  // (-b) x2, exactly -(b x2)): equal bits, with either evaluator.
  const InvertedPendulumPlant compiled(1.3, 0.25);
  const auto expression = MakeExpressionPlant(PendulumSpec(1.3, 0.25, GetParam()));
  std::mt19937 random(20261216u);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector x{{value(random), value(random)}};
    const Vector u{{value(random)}};
    Vector f_compiled(2), f_expression(2), y_compiled(1), y_expression(1);
    Matrix a_compiled(2, 2), b_compiled(2, 1), a_expression(2, 2), b_expression(2, 1);
    Matrix c_compiled(1, 2), c_expression(1, 2);
    compiled.DynamicsAndJacobians(0.0, x, u, f_compiled, a_compiled, b_compiled);
    expression->DynamicsAndJacobians(0.0, x, u, f_expression, a_expression, b_expression);
    EXPECT_EQ(f_expression, f_compiled);
    EXPECT_EQ(a_expression, a_compiled);
    EXPECT_EQ(b_expression, b_compiled);
    expression->Dynamics(0.0, x, u, f_expression);
    EXPECT_EQ(f_expression, f_compiled);
    a_expression.setConstant(7.0);
    b_expression.setConstant(7.0);
    expression->DynamicsJacobians(0.0, x, u, a_expression, b_expression);
    EXPECT_EQ(a_expression, a_compiled);
    EXPECT_EQ(b_expression, b_compiled);
    compiled.Output(x, y_compiled);
    expression->Output(x, y_expression);
    EXPECT_EQ(y_expression, y_compiled);
    compiled.OutputJacobian(x, c_compiled);
    expression->OutputJacobian(x, c_expression);
    EXPECT_EQ(c_expression, c_compiled);
  }
}

INSTANTIATE_TEST_SUITE_P(BothEvaluators, ExpressionPendulumTest,
                         ::testing::Values("tape", "muparser"));

struct LookaheadCase {
  std::string integrator;
  std::string method;
  std::string evaluator;
};

std::vector<LookaheadCase> EveryIntegratorAndMethod() {
  std::vector<LookaheadCase> cases;
  for (const std::string& integrator : IntegratorNames()) {
    for (const std::string method : {"integrator", "finite-difference"}) {
      for (const std::string evaluator : {"tape", "muparser"}) {
        cases.push_back({integrator, method, evaluator});
      }
    }
  }
  return cases;
}

class ExpressionPendulumLookaheadTest : public ::testing::TestWithParam<LookaheadCase> {};

TEST_P(ExpressionPendulumLookaheadTest, EqualsTheCompiledPendulumToOneInTenToTheFourteen) {
  // The right-hand sides are equal bit for bit (test above), so each integrator does the same
  // arithmetic on both plants; 1e-14 relative is the required bound, left for a libm that
  // rounded a fused sincos differently from sin and cos (one ulp, amplified through the
  // differences of finite-difference dg/du by about 1 / step ~ 1e5: still below 1e-14 only
  // because it does not happen here). reference-mp runs both plants' models in
  // cpp_bin_float_50 at 1e-26 (a reference's tolerance) and rounds to double: the two models
  // agree to ~1e-50 (ExtendedPrecisionTapeTest), so the doubles are equal unless a value lies
  // within that of a rounding boundary; with the same doubles for g, finite differences agree
  // too, and 1e-14 is the same bound.
  const LookaheadCase& c = GetParam();
  const InvertedPendulumPlant compiled(1.0, 0.2);
  const auto expression = MakeExpressionPlant(PendulumSpec(1.0, 0.2, c.evaluator));
  for (const double horizon : {0.15, 1.0}) {
    PredictorConfig config;
    config.horizon = horizon;
    config.lookahead.name = c.integrator;
    if (IsFixedStepIntegratorName(c.integrator)) config.lookahead.step_count = 100;
    if (IntegratorReadsTolerances(c.integrator)) {  // a fixed-step scheme refuses them
      config.lookahead.rtol = c.integrator == "reference-mp" ? 1e-26 : 1e-9;
      config.lookahead.atol = c.integrator == "reference-mp" ? 1e-26 : 1e-11;
    }
    config.derivative_method = c.method;
    Predictor on_compiled(compiled, config);
    Predictor on_expression(*expression, config);
    for (const Vector& x : {Vector{{0.3, -0.2}}, Vector{{-1.1, 0.8}}, Vector{{2.5, 0.05}}}) {
      const Vector u{{0.4}};
      const Prediction expected = on_compiled.Predict(0.5, x, u, true);
      const Prediction& actual = on_expression.Predict(0.5, x, u, true);
      EXPECT_LE(RelativeDifference(actual.g, expected.g), 1e-14) << "T = " << horizon;
      EXPECT_LE(RelativeDifference(actual.dg_du, expected.dg_du), 1e-14) << "T = " << horizon;
      EXPECT_LE(RelativeDifference(actual.dg_dx, expected.dg_dx), 1e-14) << "T = " << horizon;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryIntegrator, ExpressionPendulumLookaheadTest,
                         ::testing::ValuesIn(EveryIntegratorAndMethod()),
                         [](const ::testing::TestParamInfo<LookaheadCase>& info) {
                           return test::GoogleTestName(info.param.integrator + "_" +
                                                       info.param.method + "_" +
                                                       info.param.evaluator);
                         });

TEST(ExpressionPlantTest, AnalyticDerivativeMethodIsRefusedAsForTheCompiledPendulum) {
  // "analytic" is the LTI closed form: refused for any plant that is not an LtiPlant.
  PredictorConfig config;
  config.derivative_method = "analytic";
  const auto expression = MakeExpressionPlant(PendulumSpec(1.0, 0.2));
  const InvertedPendulumPlant compiled;
  EXPECT_THROW({ Predictor predictor(*expression, config); }, std::invalid_argument);
  EXPECT_THROW({ Predictor predictor(compiled, config); }, std::invalid_argument);
}

// A plant written for double only: the pendulum's f and h through the virtual functions, no
// extended-precision model.
class DoubleOnlyPendulum final : public Plant {
 public:
  std::string name() const override { return "double-only-pendulum"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  int output_dimension() const override { return 1; }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    pendulum_.Dynamics(t, x, u, xdot);
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { pendulum_.Output(x, y); }

 private:
  InvertedPendulumPlant pendulum_{1.0, 0.2};
};

TEST(ExpressionPlantTest, ReferenceMpAcceptsExpressionPlantsAndRefusesDoubleOnlyPlantsByName) {
  // Expression plants have an extended-precision model (the tape in cpp_bin_float_50, with
  // either evaluator); a Plant written for double only is refused when the predictor is built,
  // naming the plant.
  PredictorConfig config;
  config.horizon = 0.15;
  config.lookahead.name = "reference-mp";
  config.lookahead.rtol = 1e-20;
  config.lookahead.atol = 1e-20;
  for (const std::string evaluator : {"tape", "muparser"}) {
    const auto expression = MakeExpressionPlant(PendulumSpec(1.0, 0.2, evaluator));
    EXPECT_NE(expression->extended_precision_model(), nullptr) << evaluator;
    Predictor on_expression(*expression, config);
    EXPECT_NO_THROW(on_expression.Predict(0.0, Vector{{0.3, -0.2}}, Vector{{0.4}}, true));
  }
  const DoubleOnlyPendulum double_only;
  EXPECT_EQ(double_only.extended_precision_model(), nullptr);
  try {
    Predictor on_double_only(double_only, config);
    ADD_FAILURE() << "reference-mp accepted a plant written for double only";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("written for double only"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find(double_only.name()), std::string::npos)
        << error.what();
  }
}

// A model for the Jacobian checks, with the box its random points come from.
struct JacobianModel {
  std::string label;
  ExpressionPlantSpec spec;
  double low;
  double high;
};

std::vector<JacobianModel> FiveModels() {
  std::vector<JacobianModel> models;
  ExpressionPlantSpec trig;  // a cart-pole-like system: products of sines, cosines, tan, atan
  trig.states = {"p", "th", "v", "w"};
  trig.inputs = {"F"};
  trig.parameters = {{"m", 0.3}, {"l", 0.7}, {"g", 9.81}};
  trig.f = {"v", "w", "(F + m*l*sin(th)*w^2 - m*g*sin(th)*cos(th)) / (1 + m*sin(th)^2)",
            "(g*sin(th) - cos(th)*F/(1 + m)) / l + atan(v)*tan(th/4)"};
  trig.h = {"p + l*sin(th)"};
  models.push_back({"trigonometric", trig, -1.2, 1.2});

  ExpressionPlantSpec polynomial;  // Lorenz-like with a cubic and a quartic term
  polynomial.states = {"x", "y", "z"};
  polynomial.inputs = {"u"};
  polynomial.parameters = {{"s", 10.0}, {"r", 28.0}, {"q", 8.0 / 3.0}};
  polynomial.f = {"s*(y - x) + u^2", "x*(r - z) - y + x^3/7", "x*y - q*z + (x - z)^4/100"};
  polynomial.h = {"x^2 + 2*y*z - s*z^3/1000"};
  models.push_back({"polynomial", polynomial, -2.0, 2.0});

  ExpressionPlantSpec rational;  // rational functions, nested divisions
  rational.states = {"x1", "x2"};
  rational.inputs = {"u1"};
  rational.parameters = {{"c", 0.4}, {"k", 2.0}};
  rational.f = {"x2 / (1 + x1^2)", "(u1 - c*x2)/(1 + x1^2) - k*x1/(2 + x2^2 + 1/(3 + u1^2))"};
  rational.h = {"x1/(1 + x2^2)"};
  models.push_back({"rational", rational, -2.0, 2.0});

  ExpressionPlantSpec exponential;  // an Arrhenius reactor: exp, log, sqrt, powers
  exponential.states = {"ca", "temp"};
  exponential.inputs = {"q"};
  exponential.parameters = {{"k0", 3.0}, {"E", 2.5}, {"ta", 1.2}};
  exponential.f = {"-k0*exp(-E/temp)*ca + q*(1 - ca)",
                   "k0*exp(-E/temp)*ca - (temp - ta)*sqrt(1 + q^2) + log(1 + ca^2)"};
  exponential.h = {"exp(ca/10) * temp"};
  models.push_back({"exponential", exponential, 0.5, 2.0});

  ExpressionPlantSpec multi;  // a unicycle with drag, two inputs and two outputs
  multi.states = {"px", "py", "th", "v"};
  multi.inputs = {"a", "om"};
  multi.parameters = {{"drag", 0.3}, {"ahead", 0.05}};
  multi.f = {"v*cos(th)", "v*sin(th)", "om*cosh(v/5)", "tanh(a) - drag*v*abs(v) + asinh(om)/10"};
  multi.h = {"px + ahead*cos(th)", "py + ahead*sin(th)"};
  models.push_back({"multi-input", multi, 0.3, 1.5});  // v > 0: abs is smooth there
  return models;
}

class ExpressionJacobianTest : public ::testing::TestWithParam<JacobianModel> {};

TEST_P(ExpressionJacobianTest, SymbolicJacobiansAgreeWithCentralDifferences) {
  // The base classes' defaults are central differences with h = cbrt(eps) max(1, |z|): error
  // about eps^(2/3) ~ 4e-11 times the third derivatives (at most a few hundred here), so 1e-8
  // relative to max(1, |J|) holds with margin and would catch any wrong symbolic entry.
  const JacobianModel& model = GetParam();
  const auto plant = MakeExpressionPlant(model.spec);
  const int n = plant->state_dimension();
  const int k = plant->input_dimension();
  const int p = plant->output_dimension();
  std::mt19937 random(1234u);
  std::uniform_real_distribution<double> value(model.low, model.high);
  for (int trial = 0; trial < 20; ++trial) {
    Vector x(n), u(k);
    for (int i = 0; i < n; ++i) x(i) = value(random);
    for (int j = 0; j < k; ++j) u(j) = value(random);
    Matrix dfdx(n, n), dfdu(n, k), dhdx(p, n), fd_dfdx(n, n), fd_dfdu(n, k), fd_dhdx(p, n);
    plant->DynamicsJacobians(0.0, x, u, dfdx, dfdu);
    plant->OdeSystem::DynamicsJacobians(0.0, x, u, fd_dfdx, fd_dfdu);
    plant->OutputJacobian(x, dhdx);
    plant->Plant::OutputJacobian(x, fd_dhdx);
    const auto scale = [](const Matrix& m) { return std::max(1.0, m.lpNorm<Eigen::Infinity>()); };
    EXPECT_LE((dfdx - fd_dfdx).lpNorm<Eigen::Infinity>(), 1e-8 * scale(dfdx)) << dfdx;
    EXPECT_LE((dfdu - fd_dfdu).lpNorm<Eigen::Infinity>(), 1e-8 * scale(dfdu)) << dfdu;
    EXPECT_LE((dhdx - fd_dhdx).lpNorm<Eigen::Infinity>(), 1e-8 * scale(dhdx)) << dhdx;
    // And the Jacobians are not trivially zero: each model depends on every state.
    EXPECT_GT(dfdx.lpNorm<Eigen::Infinity>(), 0.0);
    EXPECT_GT(dfdu.lpNorm<Eigen::Infinity>(), 0.0);
  }
}

TEST_P(ExpressionJacobianTest, TapeAndMuParserAgree) {
  // Two independent evaluators of the same expressions: the tape and muParser's bytecode of
  // the printed text. They order sums and products alike but muParser multiplies by 1/b where
  // the tape divides, and folds constants its own way: a few roundings apart, 1e-13 relative
  // to max(1, |value|) (no entry here cancels badly at these points).
  const JacobianModel& model = GetParam();
  ExpressionPlantSpec with_muparser = model.spec;
  with_muparser.evaluator = "muparser";
  const auto tape = MakeExpressionPlant(model.spec);
  const auto muparser = MakeExpressionPlant(with_muparser);
  const int n = tape->state_dimension();
  const int k = tape->input_dimension();
  const int p = tape->output_dimension();
  std::mt19937 random(777u);
  std::uniform_real_distribution<double> value(model.low, model.high);
  const auto close = [](const Matrix& a, const Matrix& b) {
    return (a - b).lpNorm<Eigen::Infinity>() <= 1e-13 * std::max(1.0, b.lpNorm<Eigen::Infinity>());
  };
  for (int trial = 0; trial < 20; ++trial) {
    Vector x(n), u(k);
    for (int i = 0; i < n; ++i) x(i) = value(random);
    for (int j = 0; j < k; ++j) u(j) = value(random);
    Vector f1(n), f2(n), y1(p), y2(p);
    Matrix a1(n, n), a2(n, n), b1(n, k), b2(n, k), c1(p, n), c2(p, n);
    tape->DynamicsAndJacobians(0.0, x, u, f1, a1, b1);
    muparser->DynamicsAndJacobians(0.0, x, u, f2, a2, b2);
    tape->Output(x, y1);
    muparser->Output(x, y2);
    tape->OutputJacobian(x, c1);
    muparser->OutputJacobian(x, c2);
    EXPECT_TRUE(close(f1, f2)) << f1.transpose() << " / " << f2.transpose();
    EXPECT_TRUE(close(a1, a2)) << a1 << "\n/\n" << a2;
    EXPECT_TRUE(close(b1, b2)) << b1 << "\n/\n" << b2;
    EXPECT_TRUE(close(y1, y2)) << y1 << " / " << y2;
    EXPECT_TRUE(close(c1, c2)) << c1 << "\n/\n" << c2;
  }
}

INSTANTIATE_TEST_SUITE_P(FiveModels, ExpressionJacobianTest, ::testing::ValuesIn(FiveModels()),
                         [](const ::testing::TestParamInfo<JacobianModel>& info) {
                           return test::GoogleTestName(info.param.label);
                         });

TEST(ExpressionPlantTest, FiveStatesTakeTheIntegratorsVirtualRoute) {
  // n = 5 is beyond the fixed-size kernels (n <= 4), so Euler and RK4 call the plant's virtual
  // functions; a chain x_i' = x_{i+1} - c x_i, x_5' = u - c x_5, y = x_1 against the same
  // LtiPlant. Both evaluate each entry with one or two roundings, in orders that may differ:
  // 1e-13 relative covers that over 100 steps.
  const double c = 0.7;
  ExpressionPlantSpec spec;
  spec.states = {"x1", "x2", "x3", "x4", "x5"};
  spec.inputs = {"u"};
  spec.parameters = {{"c", c}};
  spec.f = {"x2 - c*x1", "x3 - c*x2", "x4 - c*x3", "x5 - c*x4", "u - c*x5"};
  spec.h = {"x1"};
  const auto expression = MakeExpressionPlant(spec);
  Matrix A = -c * Matrix::Identity(5, 5);
  for (int i = 0; i < 4; ++i) A(i, i + 1) = 1.0;
  Matrix B = Matrix::Zero(5, 1);
  B(4, 0) = 1.0;
  Matrix C = Matrix::Zero(1, 5);
  C(0, 0) = 1.0;
  const LtiPlant lti(A, B, C);
  for (const std::string integrator : {"euler", "rk4"}) {
    PredictorConfig config;
    config.lookahead.name = integrator;
    config.lookahead.step_count = 100;
    Predictor on_lti(lti, config);
    Predictor on_expression(*expression, config);
    const Vector x{{0.1, -0.2, 0.3, -0.4, 0.5}};
    const Vector u{{0.25}};
    const Prediction expected = on_lti.Predict(0.0, x, u, true);
    const Prediction& actual = on_expression.Predict(0.0, x, u, true);
    EXPECT_LE(RelativeDifference(actual.g, expected.g), 1e-13) << integrator;
    EXPECT_LE(RelativeDifference(actual.dg_du, expected.dg_du), 1e-13) << integrator;
    EXPECT_LE(RelativeDifference(actual.dg_dx, expected.dg_dx), 1e-13) << integrator;
  }
}

// Everything one thread computes on the plant at n points: f with its Jacobians, h with its
// Jacobian, and an Euler and an RK4 lookahead (the fixed-step kernels' route).
std::vector<double> Evaluate(const Plant& plant, int points, int offset) {
  std::vector<double> results;
  PredictorConfig euler;
  euler.horizon = 0.2;
  euler.lookahead.name = "euler";
  PredictorConfig rk4 = euler;
  rk4.lookahead.name = "rk4";
  Predictor euler_predictor(plant, euler);
  Predictor rk4_predictor(plant, rk4);
  for (int i = 0; i < points; ++i) {
    const int point = (i + offset) % points;
    const Vector x{{0.01 * point - 0.5, 0.3 - 0.002 * point, 0.1, 0.02 * point}};
    const Vector u{{0.2 + 0.001 * point}};
    Vector f(4), y(1);
    Matrix dfdx(4, 4), dfdu(4, 1), dhdx(1, 4);
    plant.DynamicsAndJacobians(0.0, x, u, f, dfdx, dfdu);
    plant.Output(x, y);
    plant.OutputJacobian(x, dhdx);
    const Prediction& a = euler_predictor.Predict(0.0, x, u, true);
    const Prediction& b = rk4_predictor.Predict(0.0, x, u, false);
    for (const Matrix& m : {Matrix(f), dfdx, dfdu, Matrix(y), dhdx, Matrix(a.g), a.dg_du,
                            a.dg_dx, Matrix(b.g), b.dg_du}) {
      results.insert(results.end(), m.data(), m.data() + m.size());
    }
  }
  return results;
}

TEST(ExpressionPlantTest, TwoThreadsOnOnePlantGetWhatOneThreadGets) {
  // Each thread takes its own evaluator from the plant's pool; a shared one would mix the
  // variables of the two threads (muParser reads them from the evaluator), and the results
  // would differ from the single thread's. The two threads walk the points from different
  // starting points, so they evaluate different points at the same time.
  const auto plant = MakeExpressionPlant(FiveModels()[0].spec);
  constexpr int kPoints = 200;
  const std::vector<double> alone_first = Evaluate(*plant, kPoints, 0);
  const std::vector<double> alone_second = Evaluate(*plant, kPoints, kPoints / 2);
  for (int round = 0; round < 5; ++round) {
    std::vector<double> first, second;
    std::thread one([&] { first = Evaluate(*plant, kPoints, 0); });
    std::thread two([&] { second = Evaluate(*plant, kPoints, kPoints / 2); });
    one.join();
    two.join();
    EXPECT_EQ(first, alone_first) << "round " << round;
    EXPECT_EQ(second, alone_second) << "round " << round;
  }
}

}  // namespace
}  // namespace lookahead
