// The settings schema: the table's invariants (one entry per name, flag, key and keyword; every
// entry applies), the one value check every front-end shares, the layers of given settings and
// the rule "a setting the case would not read is refused", on a plant the toolkit does not ship.

#include "lookahead/simulation/case_settings.h"

#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>

#include "lookahead/control/constant_reference.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "test_utilities/duffing_case.h"
#include "test_utilities/duffing_plant.h"
#include "test_utilities/expect_invalid_argument.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

ClosedLoopCase DuffingSettingsCase() { return test::DuffingTrackingCase(); }

GivenSetting Given(const std::string& name, SettingValue value, std::string origin, int layer) {
  const CaseSetting* setting = FindCaseSetting(name);
  EXPECT_NE(setting, nullptr) << name;
  return {setting, CheckSettingValue(*setting, std::move(value)), std::move(origin), layer};
}

TEST(CaseSettingsTest, EachNameFlagKeyAndKeywordBelongsToOneEntry) {
  std::set<std::string> names, flags, keys, keywords, sweep_keys;
  for (const CaseSetting& s : CaseSettings()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    if (!s.flag.empty()) {
      EXPECT_TRUE(flags.insert(s.flag).second) << s.flag;
    }
    if (!s.file_key.empty()) {
      EXPECT_TRUE(keys.insert(s.file_key).second) << s.file_key;
    }
    if (!s.python.empty()) {
      EXPECT_TRUE(keywords.insert(s.python).second) << s.python;
    }
    if (!s.sweep_key.empty()) {
      EXPECT_TRUE(sweep_keys.insert(s.sweep_key).second) << s.sweep_key;
    }
    EXPECT_NE(s.apply, nullptr) << s.name;
    EXPECT_FALSE(s.help.empty()) << s.name;
    EXPECT_FALSE(s.default_value.empty()) << s.name;
    EXPECT_EQ(s.type == SettingType::kName, s.choices != nullptr) << s.name;
    for (const std::string& other : s.excludes) EXPECT_NE(FindCaseSetting(other), nullptr) << other;
    for (const std::string& other : s.replaces) EXPECT_NE(FindCaseSetting(other), nullptr) << other;
    for (const SettingCondition& c : s.read_when) {
      for (const std::string& by : c.decided_by) EXPECT_NE(FindCaseSetting(by), nullptr) << by;
    }
  }
  EXPECT_EQ(FindCaseSettingByFlag("--sensitivity")->name, "derivative_method");
  EXPECT_EQ(FindCaseSettingByFileKey("controller.newton_damping")->flag, "--newton-damping");
  EXPECT_EQ(FindCaseSettingByPython("lookahead_steps")->file_key, "lookahead.step_count");
  EXPECT_EQ(FindCaseSettingBySweepKey("delay.samples")->name, "input_delay_samples");
  EXPECT_EQ(FindCaseSetting("no such setting"), nullptr);
}

TEST(CaseSettingsTest, SectionKeysComeFromTheTable) {
  const std::vector<std::string> loop = CaseSettingKeysOfSection("loop");
  EXPECT_EQ(loop, (std::vector<std::string>{"name", "step_size", "step_count", "rtol", "atol",
                                            "max_steps", "sensitivity_error_control"}));
  EXPECT_EQ(CaseSettingKeysOfSection("controller.input_limits"),
            (std::vector<std::string>{"lower", "upper", "gamma"}));
}

// One text for a bad value, whatever the front-end; the value is shown as given.
TEST(CaseSettingsTest, ABadValueGetsOneMessageNamingTheSettingAndTheValue) {
  const CaseSetting& alpha = *FindCaseSetting("alpha");
  test::ExpectInvalidArgument([&] { ParseSettingText(alpha, "-1"); },
                              "controller.alpha = -1: must be a number > 0");
  test::ExpectInvalidArgument([&] { CheckSettingValue(alpha, SettingValue::Number(-1.0)); },
                              "controller.alpha = -1: must be a number > 0");
  test::ExpectInvalidArgument([&] { ParseSettingText(alpha, "0x10"); },
                              "controller.alpha = 0x10: must be a number > 0");
  test::ExpectInvalidArgument([&] { ParseSettingText(*FindCaseSetting("newton"), "qr"); },
                              "controller.newton = \"qr\": must be one of lu, damped, pinv");
  test::ExpectInvalidArgument([&] { ParseSettingText(*FindCaseSetting("newton_cutoff"), "1"); },
                              "controller.newton_cutoff = 1: must be a number in (0, 1)");
  test::ExpectInvalidArgument([&] { ParseSettingText(*FindCaseSetting("lookahead_steps"), "2.5"); },
                              "lookahead.step_count = 2.5: must be an integer >= 1 and <= 1000000");
  test::ExpectInvalidArgument([&] { ParseSettingText(*FindCaseSetting("noise_seed"), "-1"); },
                              "noise_seed = -1: must be an integer >= 0");
  EXPECT_EQ(ParseSettingText(*FindCaseSetting("noise_seed"), "18446744073709551615").text,
            "18446744073709551615");
  EXPECT_EQ(ParseSettingText(*FindCaseSetting("error_window"), "[0.5, 2]").numbers,
            (std::vector<double>{0.5, 2.0}));
  test::ExpectInvalidArgument([&] { ParseSettingText(*FindCaseSetting("error_window"), "1"); },
                              "analysis.error_window = 1: must have 2 entries");
  EXPECT_EQ(ParseSettingText(alpha, "2.5").number, 2.5);
}

// Each setting's apply function sets exactly its field; the flag --dt follows the case's mode.
TEST(CaseSettingsTest, EachSettingAppliesToItsField) {
  const ClosedLoopCase base = DuffingSettingsCase();
  ClosedLoopCase c = ApplyGivenSettings(
      base, {Given("newton", SettingValue::Text("damped"), "", 0),
             Given("newton_damping", SettingValue::Number(0.25), "", 0),
             Given("input_limits", SettingValue::Text("-1:2"), "", 0),
             Given("barrier_gamma", SettingValue::Number(5.0), "", 0),
             Given("lookahead_steps", SettingValue::Number(40), "", 0),
             Given("u0", SettingValue::Numbers({0.5}), "", 0)});
  EXPECT_EQ(c.controller.newton.method, NewtonStepConfig::Method::kDamped);
  EXPECT_EQ(c.controller.newton.damping, 0.25);
  EXPECT_EQ(c.controller.input_limits.lower(0), -1.0);
  EXPECT_EQ(c.controller.input_limits.upper(0), 2.0);
  EXPECT_EQ(c.controller.input_limits.gamma, 5.0);
  EXPECT_EQ(c.predictor.lookahead.step_count, 40);
  EXPECT_EQ(c.u0(0), 0.5);
  EXPECT_NO_THROW(ValidateClosedLoopCase(c));

  ClosedLoopCase sampled = base;
  sampled.simulation.sample_period = 0.1;
  sampled = ApplyGivenSettings(sampled, {Given("dt", SettingValue::Number(0.05), "--dt", 1)});
  EXPECT_EQ(sampled.simulation.sample_period, 0.05);
  EXPECT_EQ(sampled.simulation.loop.step_size, base.simulation.loop.step_size);
}

// Layers: the file's settings first, the overrides over them; an override replaces the file's
// value of its setting and of the settings it excludes (--alpha over a schedule).
TEST(CaseSettingsTest, OverridesReplaceTheFilesValues) {
  const std::vector<GivenSetting> given = {
      Given("alpha_schedule", SettingValue::Numbers({1.0, 8.0, 2.0}), "f.toml:3:1", 0),
      Given("sample_period", SettingValue::Number(0.1), "f.toml:9:1", 0),
      Given("alpha", SettingValue::Number(3.0), "--alpha", 1),
      Given("dt", SettingValue::Number(0.02), "--dt", 1)};
  const ClosedLoopCase c = ApplyGivenSettings(DuffingSettingsCase(), given);
  EXPECT_TRUE(c.controller.gain.is_constant());
  EXPECT_EQ(c.controller.gain.final_alpha(), 3.0);
  EXPECT_EQ(c.simulation.sample_period, 0.02);  // dt of a sampled-data case is its sample period
  EXPECT_NO_THROW(RequireSettingsRead(c, given));
}

// The one rule: a given setting whose conditions fail is refused, naming the condition, what
// the case has, and the origin of the setting that decided it.
TEST(CaseSettingsTest, ASettingTheCaseWouldNotReadIsRefused) {
  const std::vector<GivenSetting> given = {
      Given("newton_damping", SettingValue::Number(0.1), "f.toml:5:18", 0),
      Given("newton", SettingValue::Text("lu"), "--newton", 1)};
  const ClosedLoopCase c = ApplyGivenSettings(DuffingSettingsCase(), given);
  test::ExpectInvalidArgument(
      [&] { RequireSettingsRead(c, given); },
      "f.toml:5:18: controller.newton_damping = 0.1: not read by this case: it is read when "
      "controller.newton = \"damped\", and the case has \"lu\" (from --newton)");

  const std::vector<GivenSetting> gamma = {Given("barrier_gamma", SettingValue::Number(5), "--barrier-gamma", 1)};
  test::ExpectInvalidArgument([&] { RequireSettingsRead(DuffingSettingsCase(), gamma); },
                              "--barrier-gamma: controller.input_limits.gamma = 5: not read");

  const std::vector<GivenSetting> seed = {
      Given("noise_seed", SettingValue::Text("3"), "grid point noise.seed=3", 1)};
  test::ExpectInvalidArgument([&] { RequireSettingsRead(DuffingSettingsCase(), seed); },
                              "noise_seed = 3: not read by this case: it is read when "
                              "simulation.sample_period is set");
}

// A new scheme's name over the file replaces the old scheme's settings: an adaptive lookahead
// drops the file's step count (it is not refused), a fixed-step one keeps it.
TEST(CaseSettingsTest, AnIntegratorNameReplacesTheOldSchemesSettings) {
  const std::vector<GivenSetting> adaptive = {
      Given("lookahead_steps", SettingValue::Number(20), "f.toml:8:1", 0),
      Given("lookahead_integrator", SettingValue::Text("cvodes-bdf"), "--lookahead-integrator", 1)};
  const ClosedLoopCase c = ApplyGivenSettings(DuffingSettingsCase(), adaptive);
  EXPECT_EQ(c.predictor.lookahead.name, "cvodes-bdf");
  EXPECT_FALSE(c.predictor.lookahead.step_count);
  EXPECT_NO_THROW(RequireSettingsRead(c, adaptive));
  const std::vector<GivenSetting> fixed = {
      Given("lookahead_steps", SettingValue::Number(20), "f.toml:8:1", 0),
      Given("lookahead_integrator", SettingValue::Text("rk4"), "--lookahead-integrator", 1)};
  EXPECT_EQ(ApplyGivenSettings(DuffingSettingsCase(), fixed).predictor.lookahead.step_count, 20);
  // In one layer the name does not replace: a file's own unread step count is refused.
  const std::vector<GivenSetting> file = {
      Given("lookahead_integrator", SettingValue::Text("cvodes-bdf"), "f.toml:7:1", 0),
      Given("lookahead_steps", SettingValue::Number(20), "f.toml:8:1", 0)};
  test::ExpectInvalidArgument(
      [&] { RequireSettingsRead(ApplyGivenSettings(DuffingSettingsCase(), file), file); },
      "f.toml:8:1: lookahead.step_count = 20: not read by this case");
}

TEST(CaseSettingsTest, SettingsOfOneLayerThatExcludeEachOtherAreRefused) {
  const std::vector<GivenSetting> given = {
      Given("lookahead_step_size", SettingValue::Number(0.01), "f.toml:7:1", 0),
      Given("lookahead_steps", SettingValue::Number(10), "f.toml:8:1", 0)};
  test::ExpectInvalidArgument([&] { RequireSettingsRead(DuffingSettingsCase(), given); },
                              "lookahead.step_count = 10: given with lookahead.step_size = 0.01 "
                              "(f.toml:7:1); give one, not both");
  // Over the file, --lookahead-steps replaces its step size.
  const std::vector<GivenSetting> over = {
      Given("lookahead_step_size", SettingValue::Number(0.01), "f.toml:7:1", 0),
      Given("lookahead_steps", SettingValue::Number(10), "--lookahead-steps", 1)};
  const ClosedLoopCase c = ApplyGivenSettings(DuffingSettingsCase(), over);
  EXPECT_EQ(c.predictor.lookahead.step_count, 10);
  EXPECT_FALSE(c.predictor.lookahead.step_size);
  EXPECT_NO_THROW(RequireSettingsRead(c, over));
}

// A study's run: a tolerance is honoured when some case reads it.
TEST(CaseSettingsTest, ARunReadsASettingWhenOneOfItsCasesDoes) {
  ClosedLoopCase fixed = DuffingSettingsCase();
  ClosedLoopCase adaptive = fixed;
  adaptive.simulation.loop.name = "cvodes-bdf";
  adaptive.simulation.loop.step_size.reset();
  const std::vector<GivenSetting> rtol = {Given("rtol", SettingValue::Number(1e-6), "--rtol", 1)};
  EXPECT_NO_THROW(RequireSettingsReadByRun({fixed, adaptive}, rtol));
  test::ExpectInvalidArgument([&] { RequireSettingsReadByRun({fixed, fixed}, rtol); },
                              "--rtol: rtol = 1e-06: not read by this case");
}

TEST(CaseSettingsTest, TheMarkdownTableHasOneRowPerEntry) {
  const std::string table = CaseSettingsMarkdownTable();
  std::size_t rows = 0;
  for (char ch : table) rows += ch == '\n';
  EXPECT_EQ(rows, CaseSettings().size() + 2);
  EXPECT_NE(table.find("| `newton_damping` | `controller.newton_damping` | `--newton-damping` |"),
            std::string::npos);
  // Every row has the header's 12 cells: a "|" inside a cell (the input box's "|u_i| <= U")
  // is escaped, else it would split the cell and shift the columns after it.
  std::size_t start = 0;
  while (start < table.size()) {
    const std::size_t end = table.find('\n', start);
    const std::string line = table.substr(start, end - start);
    int separators = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      separators += line[i] == '|' && (i == 0 || line[i - 1] != '\\');
    }
    EXPECT_EQ(separators, 13) << line;
    start = end + 1;
  }
  EXPECT_NE(table.find("U (\\|u_i\\| <= U)"), std::string::npos);
  // The excludes and replaces columns, from the entries' lists.
  EXPECT_NE(table.find("| excludes `alpha_schedule` |"), std::string::npos) << table;
  EXPECT_NE(table.find("| replaces `loop_step_size`, `loop_step_count`,"), std::string::npos);
}

// The groups: every flag belongs to a part of the run that a front-end may lack, and a setting
// of a group the run does not take is refused naming the origin, the value and the group.
TEST(CaseSettingsTest, ASettingOfAGroupTheRunDoesNotTakeIsRefused) {
  for (const CaseSetting& s : CaseSettings()) {
    if (!s.flag.empty()) {
      EXPECT_NE(s.group, SettingGroup::kRun) << s.name;
    }
  }
  EXPECT_EQ(FindCaseSetting("newton_damping")->group, SettingGroup::kControllerVariant);
  EXPECT_EQ(FindCaseSetting("lookahead_steps")->group, SettingGroup::kLookahead);
  EXPECT_EQ(FindCaseSetting("derivative_method")->group, SettingGroup::kPrediction);
  EXPECT_EQ(FindCaseSetting("alpha")->group, SettingGroup::kGain);
  EXPECT_EQ(FindCaseSetting("rtol")->group, SettingGroup::kLoop);
  const std::vector<GivenSetting> given = {
      Given("alpha", SettingValue::Number(2), "--alpha", 1),
      Given("law", SettingValue::Text("feedforward"), "--law", 1)};
  RequireSettingGroups({given[0]}, {SettingGroup::kGain}, "unused");
  test::ExpectInvalidArgument(
      [&] { RequireSettingGroups(given, {SettingGroup::kLoop, SettingGroup::kGain}, "x has none"); },
      "--law: controller.law = \"feedforward\": x has none (the controller variants (law, "
      "Newton step, input box)); drop it");
  test::ExpectInvalidArgument([&] { RequireSettingGroups(given, {}, "x has none"); },
                              "--alpha: controller.alpha = 2: x has none (the controller gain)");
}

// A flag's help text comes from its entry: help, range, unit, default and its source.
TEST(CaseSettingsTest, HelpTextIsBuiltFromTheEntry) {
  EXPECT_EQ(SettingHelpText(*FindCaseSetting("T")),
            "lookahead horizon T (> 0; unit s; default required, from the case)");
  EXPECT_EQ(SettingHelpText(*FindCaseSetting("newton_cutoff")),
            "relative singular-value cut-off of the pinv Newton step (in (0, 1); default 1e-8, "
            "from the library)");
  const std::string loop = SettingHelpText(*FindCaseSetting("loop_integrator"));
  EXPECT_NE(loop.find("one of euler, "), std::string::npos) << loop;
}

// Text settings are parsed by their apply function when checked: a bad box is refused with the
// schema's message, whatever the front-end.
TEST(CaseSettingsTest, ABadTextValueIsRefusedWhenChecked) {
  const CaseSetting& box = *FindCaseSetting("input_limits");
  test::ExpectInvalidArgument([&] { ParseSettingText(box, "3:2"); }, "input_limits = \"3:2\": ");
  EXPECT_EQ(ParseSettingText(box, "-1:2").text, "-1:2");
}

}  // namespace
}  // namespace lookahead
