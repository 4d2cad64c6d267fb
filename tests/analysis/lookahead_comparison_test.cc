#include "lookahead/analysis/lookahead_comparison.h"

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/analysis/reference_mp_prediction.h"
#include "lookahead/reporting/lookahead_comparison_report.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

// A plant the toolkit does not ship: a damped Duffing oscillator driven through a saturating
// input, x1' = x2, x2' = -x1 - x1^3 - 0.4 x2 + tanh(u), y = x1 + 0.5 x2, with exact Jacobians.
class DrivenDuffingPlant final : public Plant {
 public:
  std::string name() const override { return "driven-duffing"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  void Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot(0) = x(1);
    xdot(1) = -x(0) - x(0) * x(0) * x(0) - 0.4 * x(1) + std::tanh(u(0));
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override {
    dfdx << 0.0, 1.0, -1.0 - 3.0 * x(0) * x(0), -0.4;
    const double c = std::cosh(u(0));
    dfdu << 0.0, 1.0 / (c * c);
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { y(0) = x(0) + 0.5 * x(1); }
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& /*x*/, MatrixRef dhdx) const override {
    dhdx << 1.0, 0.5;
  }
};

LookaheadPoint PointOf(const std::string& problem, Vector x, Vector u, double T) {
  LookaheadPoint point;
  point.problem = problem;
  point.x = std::move(x);
  point.u = std::move(u);
  point.T = T;
  return point;
}

LookaheadPoint PositionPoint() {
  Vector x(2);
  x << 0.3, -0.7;
  return PointOf("position", x, Vector::Constant(1, 1.5), 0.5);
}

LookaheadPoint DuffingPoint() {
  Vector x(2);
  x << 0.8, -0.3;
  return PointOf("duffing", x, Vector::Constant(1, 0.6), 0.5);
}

// Step counts 10..160 (all in the asymptotic range of these problems: h ||df/dx|| <= 0.2) and
// two adaptive tolerances; no timing (cost counters only) to keep the test fast.
LookaheadComparisonConfig SmallConfig(const Plant& plant) {
  LookaheadComparisonConfig config;
  for (const std::string name : {"euler", "rk4"}) {
    for (int n : {10, 20, 40, 80, 160}) config.settings.push_back(FixedStepSetting(name, n));
  }
  for (double tol : {1e-6, 1e-9}) config.settings.push_back(ToleranceSetting("cvodes-bdf", tol));
  config.timing_batches = 0;
  config.agreement_methods = DefaultAgreementMethods(plant);
  return config;
}

const OrderRow& FindOrder(const LookaheadComparison& c, const std::string& integrator,
                          const std::string& quantity) {
  for (const OrderRow& row : c.orders) {
    if (row.integrator == integrator && row.quantity == quantity) return row;
  }
  throw std::logic_error("no order row " + integrator + " " + quantity);
}

// "10: 1.2e-03, 20: ..." of one scheme's errors, for failure messages.
std::string ErrorsOf(const LookaheadComparison& c, const std::string& integrator, bool dgdu) {
  std::string text;
  for (const WorkPrecisionRow& row : c.work_precision) {
    if (row.setting.config.name != integrator) continue;
    text += std::to_string(*row.setting.step_count) + ": " +
            std::to_string(dgdu ? row.error_dgdu : row.error_g) + "  ";
  }
  return text;
}

// Order tolerance 0.1 (STYLE: observed order within 0.1 of the nominal one): with h = T/N and
// N >= 10 the next term of the error expansion changes the local slope by O(h ||J||) <= 0.1 for
// Euler and the fit averages over the range; rk4's next term is O(h^5) / O(h^4) likewise.
constexpr double kOrderTolerance = 0.1;

TEST(LookaheadComparisonTest, LtiErrorsAreAgainstTheClosedFormAndOrdersAreOneAndFour) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  const LookaheadPoint point = PositionPoint();
  const LookaheadComparisonConfig config = SmallConfig(plant);
  const LookaheadComparison c =
      CompareLookaheads(plant, point, LtiClosedFormReference(plant), config);
  const LtiPrediction exact = PredictLti(plant, point.x, point.u, point.T);
  EXPECT_EQ(c.reference.g, exact.g);
  EXPECT_EQ(c.reference.dg_du, exact.dg_du);
  ASSERT_EQ(c.work_precision.size(), config.settings.size());
  for (std::size_t i = 0; i < c.work_precision.size(); ++i) {
    const WorkPrecisionRow& row = c.work_precision[i];
    EXPECT_EQ(row.problem, "position");
    EXPECT_EQ(row.setting.label, config.settings[i].label);
    // The error is the relative max-norm distance of this setting's own prediction (computed
    // here independently) to the closed form.
    const Prediction p = PredictOnce(plant, 0.0, point.x, point.u, point.T, row.setting.config);
    EXPECT_EQ(row.prediction.g, p.g);
    EXPECT_DOUBLE_EQ(row.error_g, std::abs(p.g(0) - exact.g(0)) / std::abs(exact.g(0)));
    EXPECT_DOUBLE_EQ(row.error_dgdu,
                     std::abs(p.dg_du(0, 0) - exact.dg_du(0, 0)) / std::abs(exact.dg_du(0, 0)));
    EXPECT_GT(row.statistics.rhs_evaluations, 0);
    EXPECT_TRUE(std::isnan(row.seconds_per_eval));  // timing_batches = 0
  }
  // Adaptive: tolerance 1e-9 gives an error of g within a small multiple of it (global error
  // of a mildly damped flow over T = 0.5 is a few local tolerances; observed 8x): 20x.
  EXPECT_LT(c.work_precision.back().error_g, 20 * 1e-9);
  ASSERT_EQ(c.orders.size(), 4u);  // euler g, dg/du; rk4 g, dg/du
  for (const std::string quantity : {"g", "dg/du"}) {
    const OrderRow& euler = FindOrder(c, "euler", quantity);
    const OrderRow& rk4 = FindOrder(c, "rk4", quantity);
    EXPECT_EQ(euler.expected, 1);
    EXPECT_EQ(rk4.expected, 4);
    ASSERT_TRUE(euler.order && rk4.order) << quantity;
    EXPECT_NEAR(*euler.order, 1.0, kOrderTolerance) << quantity;
    EXPECT_NEAR(*rk4.order, 4.0, kOrderTolerance) << quantity;
    EXPECT_EQ(euler.step_counts.size(), 5u);
    EXPECT_DOUBLE_EQ(euler.floor, config.round_off_floor);  // closed form: no uncertainty
  }
}

TEST(LookaheadComparisonTest, LtiDerivativeMethodsAgreeWithTheAnalyticDerivative) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  LookaheadComparisonConfig config = SmallConfig(plant);
  config.agreement_horizons = {0.15, 2.0};
  const LookaheadComparison c =
      CompareLookaheads(plant, PositionPoint(), LtiClosedFormReference(plant), config);
  // Four methods (integrator rk4, integrator cvodes-bdf, finite-difference, analytic): six
  // pairs per horizon; the closed-form reference is not added (it is the analytic method).
  ASSERT_EQ(c.agreement.size(), 12u);
  std::set<std::string> labels;
  for (const AgreementRow& row : c.agreement) {
    labels.insert(row.method_a);
    labels.insert(row.method_b);
    if (row.method_b != "analytic") continue;
    // Against the analytic dg/du: rk4 with 1000 steps errs by O(h^4) ~ 1e-14; central
    // differences of the (affine in u) rk4 map only by round-off, eps |g| / (h_fd |dg/du|) ~
    // 1e-16 / (6e-6 * 1e-2) ~ 1e-9 at T = 0.15 where dg/du ~ T^2 / 2 ~ 1e-2: below 1e-8.
    // cvodes-bdf at rtol = atol = 1e-10 errs by a few atol absolute in the sensitivity, i.e.
    // up to ~1e-8 relative to that small dg/du: below 1e-7.
    const bool cvodes = row.method_a.find("cvodes") != std::string::npos;
    EXPECT_LT(row.difference, cvodes ? 1e-7 : 1e-8) << row.method_a << " at T = " << row.T;
    if (row.method_a == "integrator (rk4 1000 steps)") {
      EXPECT_LT(row.difference, 1e-12);
    }
  }
  EXPECT_EQ(labels, (std::set<std::string>{"integrator (rk4 1000 steps)",
                                           "integrator (cvodes-bdf 1e-10)",
                                           "finite-difference (rk4 1000 steps)", "analytic"}));
}

TEST(LookaheadComparisonTest, APlantThatIsNotBuiltInGetsOrdersAndCvodesAgreesWithTheReference) {
  const DrivenDuffingPlant plant;
  const LookaheadPoint point = DuffingPoint();
  LookaheadComparisonConfig config = SmallConfig(plant);
  // Euler's dg/du error on this plant has a large second-order term: its local slope falls
  // from 1.7 (N = 10 -> 20) to 1.2 (N = 80 -> 160), 1 + O(h c2 / c1). The Euler range is moved
  // to N = 160..2560, where the slope is within a few hundredths of 1.
  for (ComparisonSetting& s : config.settings) {
    if (s.config.name == "euler") s = FixedStepSetting("euler", 16 * *s.step_count);
  }
  // Reference: rk4 with 5000 steps (h = 1e-4: error ~ h^4 ||f^(5)|| ~ 1e-16, at round-off),
  // independent of CVODES.
  IntegratorConfig reference_config = FixedStepSetting("rk4", 5000).config;
  const ComparisonReference reference = IntegratorReference(plant, reference_config);
  const LookaheadComparison c = CompareLookaheads(plant, point, reference, config);
  for (const std::string quantity : {"g", "dg/du"}) {
    ASSERT_TRUE(FindOrder(c, "euler", quantity).order);
    ASSERT_TRUE(FindOrder(c, "rk4", quantity).order);
    const bool dgdu = quantity == "dg/du";
    EXPECT_NEAR(*FindOrder(c, "euler", quantity).order, 1.0, kOrderTolerance)
        << quantity << ": " << ErrorsOf(c, "euler", dgdu);
    EXPECT_NEAR(*FindOrder(c, "rk4", quantity).order, 4.0, kOrderTolerance)
        << quantity << ": " << ErrorsOf(c, "rk4", dgdu);
    // With the next term of the expansion fitted too, within 0.05.
    ASSERT_TRUE(FindOrder(c, "rk4", quantity).order_with_next_term);
    EXPECT_NEAR(*FindOrder(c, "rk4", quantity).order_with_next_term, 4.0, 0.05)
        << quantity << ": " << ErrorsOf(c, "rk4", dgdu);
    ASSERT_TRUE(FindOrder(c, "euler", quantity).order_with_next_term);
    EXPECT_NEAR(*FindOrder(c, "euler", quantity).order_with_next_term, 1.0, 0.05)
        << quantity << ": " << ErrorsOf(c, "euler", dgdu);
  }
  // The reference is confirmed by a second, independent scheme: odeint-dopri5 at 1e-13 agrees
  // with it to ~1e-14 (1e-12 leaves a factor 100).
  const Prediction check = PredictOnce(plant, 0.0, point.x, point.u, point.T,
                                       ToleranceSetting("odeint-dopri5", 1e-13).config);
  EXPECT_LT(DifferenceOfPredictions(c.reference, check).max(), 1e-12);
  // CVODES agrees with the reference within a small multiple of its tolerance: rtol = atol
  // bound the local error of each of its few dozen steps (the sensitivity under the same error
  // control), so the global error over T = 0.5 is a few tolerances (observed 0.4-6); 20x.
  for (const WorkPrecisionRow& row : c.work_precision) {
    if (!row.setting.tolerance) continue;
    EXPECT_LT(row.error_g, 20 * *row.setting.tolerance) << row.setting.label;
    EXPECT_LT(row.error_dgdu, 20 * *row.setting.tolerance) << row.setting.label;
    EXPECT_GT(row.statistics.steps, 0);
  }
  // No analytic method on a nonlinear plant; the reference joins the agreement table.
  ASSERT_EQ(c.agreement.size(), 6u);  // 3 methods + reference: 6 pairs
  for (const AgreementRow& row : c.agreement) {
    EXPECT_NE(row.method_a, "analytic");
    // Every method is within 1e-7 of every other: the largest difference is central
    // differences' eps^(2/3) ~ 4e-11 relative, or cvodes-bdf 1e-10's global error.
    EXPECT_LT(row.difference, 1e-7) << row.method_a << " vs " << row.method_b;
  }
  EXPECT_EQ(c.agreement.back().method_b, "reference (rk4 5000 steps)");
}

TEST(LookaheadComparisonTest, PendulumRk4OrdersAreFourOnceTheNextTermIsFitted) {
  // integrator_comparison's pendulum point against reference-mp (1e-26): rk4's errors of g are
  // pre-asymptotic over N = 10..50 (exact-arithmetic local slopes 3.45, 3.81, 3.92 up to
  // N = 100; below 1e4 eps they meet round-off), so the straight line reads about 3.67; with
  // e = C h^p (1 + d h) the same points give p within 0.05 of 4 for g and dg/du.
  const InvertedPendulumPlant plant(1.0, 0.2);
  Vector x(2);
  x << std::numbers::pi / 6 + 0.1, 0.2;
  const LookaheadPoint point = PointOf("pendulum", x, Vector::Constant(1, 0.5), 0.5);
  LookaheadComparisonConfig config;
  for (int n : {10, 15, 20, 30, 50, 100, 200}) {
    config.settings.push_back(FixedStepSetting("rk4", n));
  }
  config.timing_batches = 0;
  const ReferenceMpHorizons known = PredictWithReferenceMpAt(plant, 0.0, x, point.u, {0.5}, 1e-26);
  const LookaheadComparison c =
      CompareLookaheads(plant, point, ReferenceMpReference(plant, point, known), config);
  for (const std::string quantity : {"g", "dg/du"}) {
    const OrderRow& rk4 = FindOrder(c, "rk4", quantity);
    ASSERT_TRUE(rk4.order_with_next_term && rk4.next_term_coefficient) << quantity;
    EXPECT_NEAR(*rk4.order_with_next_term, 4.0, 0.05)
        << quantity << ": " << ErrorsOf(c, "rk4", quantity == "dg/du");
  }
  // The straight line over the same points is below 3.75 for g: the case the fit is for.
  EXPECT_LT(*FindOrder(c, "rk4", "g").order, 3.75);
}

TEST(LookaheadComparisonTest, TheReferenceUncertaintyRaisesTheOrderFloor) {
  const DrivenDuffingPlant plant;
  LookaheadComparisonConfig config = SmallConfig(plant);
  config.agreement_methods.clear();
  ComparisonReference reference = IntegratorReference(plant, FixedStepSetting("rk4", 5000).config);
  reference.uncertainty_g = 1e-6;
  reference.agreement_label.reset();
  const LookaheadComparison c = CompareLookaheads(plant, DuffingPoint(), reference, config);
  const OrderRow& rk4 = FindOrder(c, "rk4", "g");
  EXPECT_DOUBLE_EQ(rk4.floor, 1e-5);  // 10 x the uncertainty
  for (int n : rk4.step_counts) {
    for (const WorkPrecisionRow& row : c.work_precision) {
      if (row.setting.config.name == "rk4" && row.setting.step_count == n) {
        EXPECT_GE(row.error_g, 1e-5);
      }
    }
  }
  EXPECT_TRUE(c.agreement.empty());
}

TEST(LookaheadComparisonTest, RowsConvertToTheStudyShapes) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  LookaheadComparisonConfig config = SmallConfig(plant);
  config.timing_batches = 1;
  config.batch_seconds = 0.0;
  const LookaheadComparison c =
      CompareLookaheads(plant, PositionPoint(), LtiClosedFormReference(plant), config);
  EXPECT_GT(c.work_precision.front().seconds_per_eval, 0.0);
  const nlohmann::json wp = WorkPrecisionRowToJson(c.work_precision.front());
  for (const char* key : {"problem", "integrator", "setting", "step_count", "tolerance",
                          "error_g", "error_dgdu", "error_dgdx", "seconds_per_eval", "rhs_evals",
                          "sensitivity_rhs_evals", "jacobian_evals", "steps", "rejected_steps",
                          "status", "reason"}) {
    EXPECT_TRUE(wp.contains(key)) << key;
  }
  EXPECT_EQ(wp.size(), 16u);
  EXPECT_EQ(wp["status"], "ok");
  EXPECT_EQ(wp["setting"], "10 steps");
  EXPECT_TRUE(wp["tolerance"].is_null());
  const nlohmann::json adaptive = WorkPrecisionRowToJson(c.work_precision.back());
  EXPECT_EQ(adaptive["setting"], "tol=1e-09");
  EXPECT_TRUE(adaptive["step_count"].is_null());
  const nlohmann::json order = OrderRowToJson(c.orders.front());
  EXPECT_EQ(order.size(), 9u);
  EXPECT_TRUE(order.contains("order_with_next_term"));
  EXPECT_TRUE(order.contains("next_term_coefficient"));
  EXPECT_EQ(order["expected_order"], 1);
  EXPECT_EQ(order["quantity"], "g");
  EXPECT_EQ(AgreementRowToJson(c.agreement.front()).size(), 5u);
  EXPECT_EQ(WorkPrecisionTable(c.work_precision).rows(), c.work_precision.size());
  EXPECT_EQ(OrdersTable(c.orders).header().at(3), "observed_order");
  EXPECT_EQ(AgreementTable(c.agreement).header().back(), "max_rel_diff");
}

// x' = -x^3 + u, y = x: from x = 10 over T = 1, forward Euler with h >= 0.025 overshoots into
// a double-exponential blow-up (10 -> -90 -> 72810 -> ...) and leaves the floating-point range;
// h = 0.0125 and below converge (h = 0.001 and below in Euler's asymptotic range). Such
// settings are diverged rows, the comparison goes on.
class CubicDecayPlant final : public Plant {
 public:
  std::string name() const override { return "cubic-decay"; }
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 1; }
  void Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot(0) = -x(0) * x(0) * x(0) + u(0);
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double /*t*/, const VectorConstRef& x, const VectorConstRef& /*u*/,
                         MatrixRef dfdx, MatrixRef dfdu) const override {
    dfdx(0, 0) = -3.0 * x(0) * x(0);
    dfdu(0, 0) = 1.0;
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { y(0) = x(0); }
};

TEST(LookaheadComparisonTest, ASettingThatGoesNonFiniteIsADivergedRowAndTheRestIsMeasured) {
  const CubicDecayPlant plant;
  LookaheadComparisonConfig config;
  for (int n : {10, 20, 40, 1000, 2000, 4000}) {
    config.settings.push_back(FixedStepSetting("euler", n));
  }
  config.settings.push_back(ToleranceSetting("cvodes-bdf", 1e-8));
  config.timing_batches = 1;
  config.batch_seconds = 0.0;
  const LookaheadPoint point =
      PointOf("cubic", Vector::Constant(1, 10.0), Vector::Constant(1, 0.0), 1.0);
  const ComparisonReference reference =
      IntegratorReference(plant, ToleranceSetting("cvodes-bdf", 1e-12, 1e-14).config);
  const LookaheadComparison c = CompareLookaheads(plant, point, reference, config);
  ASSERT_EQ(c.work_precision.size(), config.settings.size());
  for (std::size_t i = 0; i < c.work_precision.size(); ++i) {
    const WorkPrecisionRow& row = c.work_precision[i];
    const bool coarse = i < 3;  // h = 0.1, 0.05, 0.025
    EXPECT_EQ(row.diverged, coarse) << row.setting.label << ": " << row.reason;
    EXPECT_EQ(std::isnan(row.error_g), coarse) << row.setting.label;
    EXPECT_EQ(std::isnan(row.seconds_per_eval), coarse) << row.setting.label;
    EXPECT_EQ(WorkPrecisionRowToJson(row)["status"], coarse ? "diverged" : "ok");
    if (coarse) {
      EXPECT_NE(row.reason.find("NON_FINITE"), std::string::npos) << row.reason;
    } else {
      EXPECT_LT(row.error_g, 0.1) << row.setting.label;
    }
  }
  // The order of Euler from the steps after the last diverged one.
  const OrderRow& order = FindOrder(c, "euler", "g");
  EXPECT_EQ(order.step_counts, (std::vector<int>{1000, 2000, 4000}));
  ASSERT_TRUE(order.order.has_value());
  EXPECT_NEAR(*order.order, 1.0, 0.2);
  EXPECT_EQ(WorkPrecisionTable(c.work_precision).header().back(), "status");
}

TEST(LookaheadComparisonTest, RelativeNormsAreRelativeToTheReference) {
  Matrix a(1, 2), b(1, 2);
  a << 1.0, 2.0;
  b << 1.0, 4.0;
  EXPECT_DOUBLE_EQ(RelativeMaxNormError(a, b), 0.5);       // |2 - 4| / 4
  EXPECT_DOUBLE_EQ(RelativeMaxNormDifference(a, b), 0.5);  // symmetric: / max(2, 4)
  EXPECT_DOUBLE_EQ(RelativeMaxNormError(b, Matrix::Zero(1, 2)), 4.0);  // absolute at zero
  EXPECT_THROW(RelativeMaxNormError(a, Matrix::Zero(2, 1)), std::invalid_argument);
  EXPECT_EQ(ShortIntegratorLabel(ToleranceSetting("cvodes-bdf", 1e-10).config),
            "cvodes-bdf 1e-10");
  EXPECT_EQ(ShortIntegratorLabel(FixedStepSetting("rk4", 1000).config), "rk4 1000 steps");
  EXPECT_NEAR(RelativeMaxNormError(a, a), 0.0, kEps);
}

// The message names the field: "Invalid <context>: <field> = ...", or, for a nested config,
// "<context> <field>: Invalid ..." (a field given with ": Invalid" is matched as it is).
void ExpectInvalidNaming(const std::function<void()>& call, const std::string& field) {
  const std::string expected = field.find(": ") != std::string::npos ? field : field + " = ";
  try {
    call();
    ADD_FAILURE() << "no exception; expected one naming " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
}

TEST(LookaheadComparisonTest, BadArgumentsAreRefusedByName) {
  const DrivenDuffingPlant plant;
  const ComparisonReference reference =
      IntegratorReference(plant, FixedStepSetting("rk4", 100).config);
  const LookaheadPoint point = DuffingPoint();
  const auto run = [&](LookaheadComparisonConfig config, LookaheadPoint p,
                       ComparisonReference r) {
    return [&plant, config, p, r] { CompareLookaheads(plant, p, r, config); };
  };
  const LookaheadComparisonConfig good = SmallConfig(plant);
  LookaheadComparisonConfig config = good;
  config.settings.clear();
  ExpectInvalidNaming(run(config, point, reference), "settings");
  config = good;
  config.settings[0].step_count.reset();
  ExpectInvalidNaming(run(config, point, reference), "settings[0].step_count");
  config = good;
  config.settings[1].step_count = 0;
  ExpectInvalidNaming(run(config, point, reference), "settings[1].step_count");
  config = good;
  config.settings[1].step_count = 7;  // config.step_count is 20
  ExpectInvalidNaming(run(config, point, reference), "settings[1].step_count");
  config = good;
  config.timing_batches = 4;
  ExpectInvalidNaming(run(config, point, reference), "timing_batches");
  config = good;
  config.batch_seconds = -1.0;
  ExpectInvalidNaming(run(config, point, reference), "batch_seconds");
  config = good;
  config.min_asymptotic_steps = 0;
  ExpectInvalidNaming(run(config, point, reference), "min_asymptotic_steps");
  config = good;
  config.agreement_horizons = {0.5, -1.0};
  ExpectInvalidNaming(run(config, point, reference), "agreement_horizons[1]");
  config = good;
  config.settings[2].config.step_count = -3;
  ExpectInvalidNaming(run(config, point, reference), "settings[2].config: Invalid");
  config = good;
  config.agreement_methods[1].derivative_method = "secant";
  ExpectInvalidNaming(run(config, point, reference),
                      "agreement_methods[1].derivative_method: Invalid");
  LookaheadPoint bad = point;
  bad.T = 0.0;
  ExpectInvalidNaming(run(good, bad, reference), "T");
  bad = point;
  bad.x = Vector::Zero(3);
  ExpectInvalidNaming(run(good, bad, reference), "x size");
  bad = point;
  bad.u(0) = std::nan("");
  ExpectInvalidNaming(run(good, bad, reference), "u[0]");
  ComparisonReference no_reference = reference;
  no_reference.predict = nullptr;
  ExpectInvalidNaming(run(good, point, no_reference), "predict");
  ComparisonReference negative = reference;
  negative.uncertainty_dgdu = -1.0;
  ExpectInvalidNaming(run(good, point, negative), "uncertainty_dgdu");
  ExpectInvalidNaming([] { NominalOrder("cvodes-bdf"); }, "name");
}

}  // namespace
}  // namespace lookahead
