#include "lookahead/analysis/case_boundary.h"

#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/analysis/discrete_step_jacobian.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/reporting/case_boundary_report.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

// A plant the toolkit does not ship: a damped oscillator with a cubic spring (Duffing),
// x1' = x2, x2' = -k x1 - beta x1^3 - c x2 + u, y = x1, with analytic Jacobians.
class DuffingPlant final : public Plant {
 public:
  std::string name() const override { return "duffing"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  void Dynamics(double, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot(0) = x(1);
    xdot(1) = -k_ * x(0) - beta_ * x(0) * x(0) * x(0) - c_ * x(1) + u(0);
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double, const VectorConstRef& x, const VectorConstRef&, MatrixRef dfdx,
                         MatrixRef dfdu) const override {
    dfdx << 0.0, 1.0, -k_ - 3.0 * beta_ * x(0) * x(0), -c_;
    dfdu << 0.0, 1.0;
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { y(0) = x(0); }
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef&, MatrixRef dhdx) const override { dhdx << 1.0, 0.0; }

 private:
  double k_ = 1.0, beta_ = 0.5, c_ = 0.3;
};

// The position example of the paper (Eq. 26), ramp coordinates, target x1 -> 0.
CaseBoundarySpec PositionSpec(double a, double alpha) {
  CaseBoundarySpec spec;
  spec.plant = std::make_shared<const LtiPlant>(MakePositionWithDrag(a, 2.0));
  spec.target = Vector::Zero(1);
  spec.alpha = alpha;
  spec.T_range = {0.02, 10.0, 120, true};
  return spec;
}

const CaseBoundaryRow& RowOf(const std::vector<CaseBoundaryRow>& rows, const std::string& loop) {
  for (const CaseBoundaryRow& row : rows) {
    if (row.loop.integrator == loop) return row;
  }
  throw std::logic_error("no row for loop " + loop);
}

TEST(CaseBoundaryTest, ContinuousCrossingIsProposition2sClosedForm) {
  for (const auto& [a, alpha] : {std::pair{-1.0, 1.0}, std::pair{0.5, 5.0}}) {
    for (const std::string method : {"analytic", "integrator"}) {
      CaseBoundarySpec spec = PositionSpec(a, alpha);
      spec.loops = {{"continuous", 0.0}};
      spec.lookahead.derivative_method = method;
      spec.search.absolute_tolerance = 1e-10;
      const std::vector<CaseBoundaryRow> rows = FindCaseBoundaries(spec);
      ASSERT_EQ(rows.size(), 1u);
      ASSERT_EQ(rows[0].crossings.size(), 1u);
      const Crossing& crossing = rows[0].crossings[0];
      // The root lies in the final bracket (width <= the tolerance) of the computed indicator,
      // whose own root is off the exact one by the rounding of max Re lambda (a few eps |J|
      // over a slope of order 1): the tolerance plus 1e-12. The Runge-Kutta lookahead does not
      // move this plant's continuous boundary (dg/dx2 - a dg/du = T exactly).
      EXPECT_NEAR(crossing.location, PositionExampleCriticalHorizon(a, alpha), 1e-10 + 1e-12)
          << "a = " << a << ", alpha = " << alpha << ", " << method;
      EXPECT_EQ(crossing.direction, -1);  // unstable below T*, stable above
      EXPECT_EQ(rows[0].checks.size(), 1u);
      EXPECT_FALSE(rows[0].checks[0].simulated);
    }
  }
}

TEST(CaseBoundaryTest, SimulatedLoopCrossingIsWhereTheStepMapsRadiusCrossesOne) {
  CaseBoundarySpec spec = PositionSpec(-1.0, 1.0);
  spec.loops = {{"euler", 0.01}};
  const double T_star = FindCaseBoundaries(spec).front().crossings.back().location;
  // The stability_boundary study's value for the paper's loop (data/golden, abs_tol 1e-10).
  EXPECT_NEAR(T_star, 0.5214427373389487, 1e-10);
  // Independently: bisection on the spectral radius of the finite-difference Jacobian of one
  // actual loop step (the map is affine: exact to about 1e-14, which moves a root of slope
  // d rho / dT ~ 0.015 by about 1e-12).
  ClosedLoopCase c;
  c.plant = spec.plant;
  c.reference = std::make_shared<const ConstantReference>(spec.target);
  auto radius_minus_one = [&](double T) {
    c.predictor.horizon = T;
    return SpectralRadius(LoopStepJacobianByFiniteDifference(c, 0.0, Vector::Zero(3), 1.0)) - 1.0;
  };
  double low = 0.4, high = 0.6;
  ASSERT_GT(radius_minus_one(low), 0.0);
  ASSERT_LT(radius_minus_one(high), 0.0);
  while (high - low > 1e-12) {
    const double middle = 0.5 * (low + high);
    (radius_minus_one(middle) > 0.0 ? low : high) = middle;
  }
  EXPECT_NEAR(T_star, 0.5 * (low + high), 1e-9);
}

TEST(CaseBoundaryTest, ConfirmingSimulationsGrowBelowAndDecayAbove) {
  CaseBoundarySpec spec = PositionSpec(-1.0, 1.0);
  spec.loops = {{"continuous", 0.0}, {"euler", 0.01}};
  spec.confirmation.enabled = true;
  spec.confirmation.t_final = 40.0;
  spec.confirmation.fit_start = 40.0 / 3.0;
  const std::vector<CaseBoundaryRow> rows = FindCaseBoundaries(spec);
  EXPECT_FALSE(RowOf(rows, "continuous").checks.at(0).simulated);
  const CrossingCheck& check = RowOf(rows, "euler").checks.at(0);
  ASSERT_TRUE(check.simulated) << check.note;
  EXPECT_TRUE(check.confirmed);
  EXPECT_GT(check.growth_rate_below, 0.0);
  EXPECT_LT(check.growth_rate_above, 0.0);
  // The simulated envelope follows ln(rho)/dt of the analysis: peaks sampled every 0.01 s over
  // 27 s bound the slope error far below 1 % of rates of about 0.011 1/s.
  EXPECT_NEAR(check.growth_rate_below, check.predicted_below,
              0.01 * std::abs(check.predicted_below));
  EXPECT_NEAR(check.growth_rate_above, check.predicted_above,
              0.01 * std::abs(check.predicted_above));
  // The simulations are independent: one thread or several give the same numbers.
  spec.confirmation.threads = 1;
  const CrossingCheck serial = RowOf(FindCaseBoundaries(spec), "euler").checks.at(0);
  EXPECT_EQ(serial.growth_rate_below, check.growth_rate_below);
  EXPECT_EQ(serial.growth_rate_above, check.growth_rate_above);
  EXPECT_EQ(serial.predicted_below, check.predicted_below);
}

TEST(CaseBoundaryTest, CrossingInAlphaAtFixedHorizon) {
  // Proposition 2 read in alpha: stable iff alpha > a + 1/T; T = 0.5, a = -1: alpha* = 1.
  CaseBoundarySpec spec = PositionSpec(-1.0, 1.0);
  spec.T = 0.5;
  spec.alpha_range = {0.1, 10.0, 100, true};
  spec.loops = {{"continuous", 0.0}, {"euler", 0.01}};
  spec.search.absolute_tolerance = 1e-10;
  spec.confirmation.enabled = true;
  spec.confirmation.t_final = 40.0;
  spec.confirmation.fit_start = 40.0 / 3.0;
  const std::vector<CaseBoundaryRow> rows = FindCaseBoundariesInAlpha(spec);
  const CaseBoundaryRow& continuous = RowOf(rows, "continuous");
  ASSERT_EQ(continuous.crossings.size(), 1u);
  EXPECT_EQ(continuous.parameter, BoundaryParameter::kAlpha);
  EXPECT_NEAR(continuous.crossings[0].location, 1.0, 1e-10 + 1e-12);  // as in T
  const CaseBoundaryRow& euler = RowOf(rows, "euler");
  ASSERT_FALSE(euler.crossings.empty());
  // The Euler loop needs more speed-up than the continuous one at this T.
  EXPECT_GT(euler.crossings.back().location, 1.0);
  const CrossingCheck& check = euler.checks.back();
  ASSERT_TRUE(check.simulated) << check.note;
  EXPECT_TRUE(check.confirmed);
  EXPECT_LT(check.growth_rate_below * check.growth_rate_above, 0.0);
  const nlohmann::json j = CaseBoundaryRowToJson(euler);
  EXPECT_TRUE(j.contains("alpha_star"));
  EXPECT_TRUE(j["simulation_checks"][0].contains("alpha_below"));
  EXPECT_EQ(j["T"].get<double>(), 0.5);
}

TEST(CaseBoundaryTest, APlantThatIsNotBuiltInGetsAConfirmedCrossing) {
  CaseBoundarySpec spec;
  spec.plant = std::make_shared<const DuffingPlant>();
  spec.target = Vector::Constant(1, 0.5);
  spec.alpha = 2.0;
  spec.T_range = {0.05, 10.0, 120, true};
  spec.loops = {{"continuous", 0.0}, {"euler", 0.01}, {"rk4", 0.02}};
  spec.confirmation.enabled = true;
  spec.confirmation.t_final = 60.0;
  spec.confirmation.fit_start = 20.0;
  const std::vector<CaseBoundaryRow> rows = FindCaseBoundaries(spec);
  ASSERT_EQ(rows.size(), 3u);
  for (const CaseBoundaryRow& row : rows) {
    EXPECT_EQ(row.plant, "duffing");
    ASSERT_FALSE(row.crossings.empty()) << row.loop.integrator;
    for (std::size_t i = 0; i < row.crossings.size(); ++i) {
      const Crossing& crossing = row.crossings[i];
      EXPECT_LE(crossing.upper - crossing.lower, spec.search.absolute_tolerance);
      if (row.loop.integrator == "continuous") continue;
      const CrossingCheck& check = row.checks[i];
      ASSERT_TRUE(check.simulated) << check.note;
      EXPECT_TRUE(check.confirmed) << row.loop.integrator << " T* = " << crossing.location
                                   << ": " << check.growth_rate_below << ", "
                                   << check.growth_rate_above;
    }
  }
  // The discrete loops' boundaries lie near the continuous one (they converge as dt -> 0).
  const double continuous = RowOf(rows, "continuous").crossings.back().location;
  EXPECT_NEAR(RowOf(rows, "euler").crossings.back().location, continuous, 0.1 * continuous);
}

TEST(CaseBoundaryTest, RowJsonHasTheStudysKeys) {
  CaseBoundarySpec spec = PositionSpec(-1.0, 1.0);
  spec.label = "position-with-drag";
  spec.analytic = 0.5;
  spec.loops = {{"continuous", 0.0}};
  const nlohmann::json j = CaseBoundaryRowToJson(FindCaseBoundaries(spec).front());
  for (const char* key : {"plant", "alpha", "loop_integrator", "dt", "lookahead_integrator",
                          "lookahead_steps", "derivative_method", "T_star",
                          "crossing_directions", "T_star_analytic", "T_star_minus_analytic",
                          "simulation_checks"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["plant"], "position-with-drag");
  EXPECT_TRUE(j["dt"].is_null());
  EXPECT_EQ(j["lookahead_steps"], 100);
  EXPECT_NEAR(j["T_star_minus_analytic"].get<double>(), 0.0, 1e-11);
  EXPECT_FALSE(j.contains("rtol"));
}

void ExpectRefusedNaming(const CaseBoundarySpec& spec, const std::string& field) {
  try {
    FindCaseBoundaries(spec);
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

TEST(CaseBoundaryTest, BadArgumentsAreRefusedByName) {
  CaseBoundarySpec spec = PositionSpec(-1.0, 1.0);
  CaseBoundarySpec bad = spec;
  bad.T_range.max = bad.T_range.min;  // empty range
  ExpectRefusedNaming(bad, "T_range.max");
  bad = spec;
  bad.T_range.min = 0.0;
  ExpectRefusedNaming(bad, "T_range.min");
  bad = spec;
  bad.T_range.points = 1;
  ExpectRefusedNaming(bad, "T_range.points");
  bad = spec;  // beyond the limit: refused before its grid is made or searched
  bad.T_range.points = kMaxBoundaryRangePoints + 1;
  ExpectRefusedNaming(bad, "T_range.points");
  bad = spec;
  bad.loops = {{"continuous", 0.0}, {"leapfrog", 0.01}};
  ExpectRefusedNaming(bad, "loops[1].integrator");
  bad = spec;
  bad.loops = {{"euler", -0.01}};
  ExpectRefusedNaming(bad, "loops[0].dt");
  bad = spec;
  bad.lookahead.integrator.name = "leapfrog";
  ExpectRefusedNaming(bad, "lookahead.integrator.name");
  bad = spec;
  bad.plant = nullptr;
  ExpectRefusedNaming(bad, "plant");
  bad = spec;
  bad.target = Vector::Zero(2);
  ExpectRefusedNaming(bad, "target");
  bad = spec;
  bad.alpha = 0.0;
  ExpectRefusedNaming(bad, "alpha");
  bad = spec;
  bad.confirmation.enabled = true;
  bad.confirmation.fit_start = bad.confirmation.t_final;
  ExpectRefusedNaming(bad, "confirmation.fit_start");
  CaseBoundarySpec in_alpha = spec;
  in_alpha.alpha_range.min = -1.0;
  EXPECT_THROW(FindCaseBoundariesInAlpha(in_alpha), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
