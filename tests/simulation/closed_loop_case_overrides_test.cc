// ApplyCaseOverrides and its rules, which every front-end passes through (the shared flags of
// the studies and case-file programs, the sweep's points, Python's run_case): each override
// replaces exactly its setting; a setting the new scheme does not read goes with the old one;
// a tolerance no integrator of the run reads is refused by name; a case file's label is marked
// with what replaced the file's settings.

#include "lookahead/simulation/closed_loop_case_overrides.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "lookahead/control/constant_reference.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "test_utilities/duffing_case.h"
#include "test_utilities/duffing_plant.h"
#include "test_utilities/expect_invalid_argument.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

ClosedLoopCase DuffingOverridesCase() { return test::DuffingTrackingCase("duffing, T = 0.5"); }

TEST(ApplyCaseOverridesTest, NoOverrideLeavesTheCaseAsItWas) {
  const ClosedLoopCase c = DuffingOverridesCase();
  const ClosedLoopCase same = ApplyCaseOverrides(c, CaseOverrides{});
  EXPECT_EQ(same.label, c.label);
  EXPECT_EQ(same.predictor.horizon, c.predictor.horizon);
  EXPECT_EQ(same.simulation.loop.name, c.simulation.loop.name);
  EXPECT_EQ(same.simulation.loop.step_size, c.simulation.loop.step_size);
  EXPECT_EQ(same.predictor.lookahead.step_count, c.predictor.lookahead.step_count);
  EXPECT_TRUE(CaseOverrides{}.empty());
}

TEST(ApplyCaseOverridesTest, EachOverrideReplacesItsSetting) {
  CaseOverrides o;
  o.Set("T", SettingValue::Number(0.2));
  o.Set("alpha", SettingValue::Number(8.0));
  o.Set("dt", SettingValue::Number(0.005));
  o.Set("lookahead_steps", SettingValue::Number(40));
  o.Set("preview", SettingValue::Text("t"));
  o.Set("derivative_method", SettingValue::Text("finite-difference"));
  const ClosedLoopCase c = ApplyCaseOverrides(DuffingOverridesCase(), o);
  EXPECT_EQ(c.predictor.horizon, 0.2);
  EXPECT_TRUE(c.controller.gain.is_constant());
  EXPECT_EQ(c.controller.gain.final_alpha(), 8.0);
  EXPECT_EQ(c.simulation.loop.step_size, 0.005);
  EXPECT_FALSE(c.simulation.loop.step_count);
  EXPECT_EQ(c.predictor.lookahead.step_count, 40);
  EXPECT_FALSE(c.predictor.lookahead.step_size);
  EXPECT_EQ(c.controller.preview, ControllerConfig::ReferencePreview::kCurrent);
  EXPECT_EQ(c.predictor.derivative_method, "finite-difference");
  EXPECT_EQ(c.label, "duffing, T = 0.5");  // marking the label is the case file's
  EXPECT_NO_THROW(ValidateClosedLoopCase(c));
}

// In sampled-data mode dt is the sample period, not the loop step.
TEST(ApplyCaseOverridesTest, DtOfASampledDataCaseIsItsSamplePeriod) {
  ClosedLoopCase sampled = DuffingOverridesCase();
  sampled.simulation.sample_period = 0.1;
  CaseOverrides o;
  o.Set("dt", SettingValue::Number(0.05));
  const ClosedLoopCase c = ApplyCaseOverrides(sampled, o);
  EXPECT_EQ(c.simulation.sample_period, 0.05);
  EXPECT_EQ(c.simulation.loop.step_size, sampled.simulation.loop.step_size);
}

// rtol and atol reach the schemes that read them; a new name drops the old one's settings it
// does not read (an adaptive name the step settings, a fixed-step name the tolerances,
// max_steps and sensitivity_error_control).
TEST(ApplyCaseOverridesTest, TolerancesGoToTheAdaptiveSchemesOnly) {
  CaseOverrides o;
  o.Set("loop_integrator", SettingValue::Text("cvodes-bdf"));
  o.Set("rtol", SettingValue::Number(1e-6));
  o.Set("atol", SettingValue::Number(1e-9));
  const ClosedLoopCase c = ApplyCaseOverrides(DuffingOverridesCase(), o);
  EXPECT_EQ(c.simulation.loop.rtol, 1e-6);
  EXPECT_EQ(c.simulation.loop.atol, 1e-9);
  EXPECT_FALSE(c.simulation.loop.step_size);
  EXPECT_EQ(c.predictor.lookahead.rtol, IntegratorConfig{}.rtol);  // euler reads none
  EXPECT_EQ(c.predictor.lookahead.atol, IntegratorConfig{}.atol);
  EXPECT_NO_THROW(ValidateClosedLoopCase(c));
  EXPECT_NO_THROW(RequireSettingsRead(c, o.given()));

  ClosedLoopCase adaptive = DuffingOverridesCase();
  adaptive.simulation.loop.name = "odeint-dopri5";
  adaptive.simulation.loop.step_size.reset();
  adaptive.simulation.loop.rtol = 1e-5;
  adaptive.simulation.loop.atol = 1e-7;
  adaptive.simulation.loop.max_steps = 500;
  adaptive.simulation.loop.sensitivity_error_control = false;
  CaseOverrides fixed;
  fixed.Set("loop_integrator", SettingValue::Text("rk4"));
  const ClosedLoopCase back = ApplyCaseOverrides(adaptive, fixed);
  EXPECT_EQ(back.simulation.loop.rtol, IntegratorConfig{}.rtol);
  EXPECT_EQ(back.simulation.loop.atol, IntegratorConfig{}.atol);
  EXPECT_EQ(back.simulation.loop.max_steps, IntegratorConfig{}.max_steps);
  EXPECT_EQ(back.simulation.loop.sensitivity_error_control,
            IntegratorConfig{}.sensitivity_error_control);
  EXPECT_NO_THROW(ValidateIntegratorConfig(back.simulation.loop));
}

TEST(ApplyCaseOverridesTest, AToleranceNoIntegratorReadsIsRefusedByName) {
  CaseOverrides o;
  o.Set("rtol", SettingValue::Number(1e12), "--rtol");
  const ClosedLoopCase c = ApplyCaseOverrides(DuffingOverridesCase(), o);
  EXPECT_EQ(IntegratorsRunBy(c), (std::vector<std::string>{"euler", "euler"}));
  test::ExpectInvalidArgument([&] { RequireSettingsRead(c, o.given()); },
                              "--rtol: rtol = 1e+12: not read by this case: it is read when the "
                              "loop or the lookahead integrator is adaptive");
  CaseOverrides a;
  a.Set("atol", SettingValue::Number(1e-3));
  ClosedLoopCase rk4 = DuffingOverridesCase();
  rk4.simulation.loop.name = "rk4";
  test::ExpectInvalidArgument([&] { RequireSettingsRead(rk4, a.given()); }, "atol = 0.001: not read");
  ClosedLoopCase adaptive = rk4;
  adaptive.predictor.lookahead.name = "cvodes-adams";
  adaptive.predictor.lookahead.step_count.reset();
  EXPECT_NO_THROW(RequireSettingsRead(adaptive, a.given()));
  EXPECT_NO_THROW(RequireSettingsReadByRun({rk4, adaptive}, a.given()));
  // "analytic" integrates nothing: its adaptive lookahead reads no tolerance.
  ClosedLoopCase analytic = DuffingOverridesCase();
  analytic.predictor.derivative_method = "analytic";
  analytic.predictor.lookahead.name = "cvodes-bdf";
  analytic.predictor.lookahead.step_count.reset();
  EXPECT_EQ(IntegratorsRunBy(analytic), (std::vector<std::string>{"euler"}));
  test::ExpectInvalidArgument([&] { RequireSettingsRead(analytic, a.given()); }, "not read");
}

TEST(ApplyCaseOverridesTest, TheLabelIsMarkedWithTheSettingsThatReplacedTheFiles) {
  EXPECT_EQ(MarkOverriddenLabel("T = 0.2, alpha = 8", nlohmann::json::object()),
            "T = 0.2, alpha = 8");
  CaseOverrides o;
  o.Set("alpha", SettingValue::Number(1e6));
  o.Set("loop_integrator", SettingValue::Text("rk4"));
  EXPECT_EQ(MarkOverriddenLabel("T = 0.2, alpha = 8", CaseOverridesToJson(o)),
            "T = 0.2, alpha = 8 (overridden: alpha = 1e+06, loop_integrator = rk4)");
  EXPECT_EQ(MarkOverriddenLabel("x", nlohmann::json{{"lookahead_steps", 40}}),
            "x (overridden: lookahead_steps = 40)");
}

}  // namespace
}  // namespace lookahead
