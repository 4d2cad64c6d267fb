// Case files: every section read into the ClosedLoopCase and CaseAnalysis it describes, and
// every class of bad file refused with FILE:LINE:COLUMN and the key.
#include "lookahead/cases/case_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/analysis/stability_map.h"
#include "lookahead/control/input_limits.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

// A complete, valid case: the paper's pendulum with every section given.
const char* const kPendulum = R"(label = "pendulum"
[plant]
type = "inverted-pendulum"
a = 1.5
b = 0.25

[reference]
type = "sinusoid"
offset = [0.5]
amplitude = [0.25]
omega = 2.0
phase = 0.1

[controller]
T = 0.2
alpha = 8
preview = "t"
derivative_method = "finite-difference"

[loop]
name = "rk4"
step_size = 0.005

[lookahead]
name = "cvodes-bdf"
rtol = 1e-9
atol = 1e-11
max_steps = 5000

[simulation]
t_final = 12.5
x0 = [0.1, -0.2]
u0 = [0.3]
output_step = 0.02

[analysis]
error_window = [2.0, 12.5]
target = [0.4]
T_range = { min = 0.05, max = 4.0, points = 50, logarithmic = false }
)";

// The text with the first occurrence of `from` replaced by `to`.
std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The error of a bad text: its key and position, and that the message contains `words`.
void ExpectError(const std::string& text, const std::string& key, int line, int column,
                 const std::string& words) {
  try {
    ParseCaseText(text, "bad.toml");
    ADD_FAILURE() << "accepted; expected an error at " << key;
  } catch (const CaseFileError& error) {
    EXPECT_EQ(error.key(), key) << error.what();
    EXPECT_EQ(error.position().line, line) << error.what();
    EXPECT_EQ(error.position().column, column) << error.what();
    EXPECT_NE(error.message().find(words), std::string::npos) << error.what();
    // "FILE:LINE:COLUMN: key: message", or the settings schema's "FILE:LINE:COLUMN: key =
    // value: message", which names the key itself.
    const std::string at = "bad.toml:" + std::to_string(line) + ":" + std::to_string(column) + ": ";
    const std::string what = error.what();
    EXPECT_TRUE(what.rfind(at + (key.empty() ? "" : key + ": "), 0) == 0 ||
                (!key.empty() && what.rfind(at + key + " = ", 0) == 0))
        << what;
  }
}

TEST(CaseFileTest, EverySectionIsRead) {
  const CaseFile file = ParseCaseText(kPendulum, "pendulum.toml");
  const ClosedLoopCase& c = file.closed_loop;
  EXPECT_EQ(c.label, "pendulum");
  ASSERT_TRUE(c.plant);
  EXPECT_EQ(c.plant->name(), "inverted-pendulum");
  Vector xdot(2);
  c.plant->Dynamics(0.0, Vector::Constant(2, 0.5), Vector::Constant(1, 0.1), xdot);
  EXPECT_DOUBLE_EQ(xdot(1), 1.5 * std::sin(0.5) - 0.25 * 0.5 + 0.1);  // a = 1.5, b = 0.25
  Vector r(1);
  c.reference->Value(1.0, r);
  EXPECT_DOUBLE_EQ(r(0), 0.5 + 0.25 * std::sin(2.0 + 0.1));
  EXPECT_EQ(c.predictor.horizon, 0.2);
  EXPECT_EQ(c.controller.gain.final_alpha(), 8.0);
  EXPECT_TRUE(c.controller.gain.is_constant());
  EXPECT_EQ(c.controller.preview, ControllerConfig::ReferencePreview::kCurrent);
  EXPECT_EQ(c.predictor.derivative_method, "finite-difference");
  EXPECT_EQ(c.simulation.loop.name, "rk4");
  EXPECT_EQ(c.simulation.loop.step_size, 0.005);
  EXPECT_FALSE(c.simulation.loop.step_count);
  EXPECT_EQ(c.predictor.lookahead.name, "cvodes-bdf");
  EXPECT_FALSE(
      c.predictor.lookahead.step_count);  // the paper's 100 steps go with the fixed-step name
  EXPECT_EQ(c.predictor.lookahead.rtol, 1e-9);
  EXPECT_EQ(c.predictor.lookahead.atol, 1e-11);
  EXPECT_EQ(c.predictor.lookahead.max_steps, 5000);
  EXPECT_EQ(c.simulation.t_final, 12.5);
  EXPECT_EQ(c.x0, (Vector(2) << 0.1, -0.2).finished());
  EXPECT_EQ(c.u0, Vector::Constant(1, 0.3));
  EXPECT_EQ(c.simulation.output_step, 0.02);
  EXPECT_FALSE(c.simulation.sample_period);
  ASSERT_TRUE(c.error_window);
  EXPECT_EQ((*c.error_window)[0], 2.0);
  EXPECT_EQ((*c.error_window)[1], 12.5);
  ASSERT_TRUE(file.analysis.target);
  EXPECT_EQ((*file.analysis.target)(0), 0.4);
  EXPECT_EQ(file.analysis.T_range.min, 0.05);
  EXPECT_EQ(file.analysis.T_range.points, 50);
  EXPECT_FALSE(file.analysis.T_range.logarithmic);
  EXPECT_EQ(CaseEquilibriumTarget(file), Vector::Constant(1, 0.4));
  EXPECT_EQ(file.PositionOf("controller.T").line, 15);
  EXPECT_EQ(file.PositionOf("controller.T").column, 5);
}

TEST(CaseFileTest, DefaultsAreThePapers) {
  const CaseFile file = ParseCaseText(R"([plant]
type = "position"
a = -1
[reference]
type = "constant"
value = [1]
[controller]
T = 1
[simulation]
t_final = 5
)", "dir/minimal.toml");
  const ClosedLoopCase& c = file.closed_loop;
  EXPECT_EQ(c.label, "minimal");  // the file's stem
  EXPECT_EQ(c.plant->name(), "position-with-drag");
  EXPECT_EQ(c.controller.gain.final_alpha(), 1.0);
  EXPECT_EQ(c.controller.preview, ControllerConfig::ReferencePreview::kAhead);
  EXPECT_EQ(c.predictor.derivative_method, "integrator");
  EXPECT_EQ(c.simulation.loop.name, "euler");
  EXPECT_EQ(c.simulation.loop.step_size, 0.01);
  EXPECT_EQ(c.predictor.lookahead.name, "euler");
  EXPECT_EQ(c.predictor.lookahead.step_count, 100);
  EXPECT_FALSE(c.error_window);  // unset: ErrorWindowOf gives [0, t_final]
  EXPECT_EQ(ErrorWindowOf(c)[0], 0.0);
  EXPECT_EQ(ErrorWindowOf(c)[1], 5.0);
  EXPECT_EQ(c.x0.size(), 0);
  ASSERT_TRUE(file.constant_reference);
  EXPECT_EQ(CaseEquilibriumTarget(file), Vector::Constant(1, 1.0));
}

TEST(CaseFileTest, LtiPlantReferencesAndSchedule) {
  const CaseFile file = ParseCaseText(R"([plant]
type = "lti"
name = "two-mass"
A = [[0, 1], [-2, -0.5]]
B = [[0], [1]]
C = [[1, 0]]
d = [0.5, 0]
[reference]
type = "sum"
[[reference.terms]]
type = "ramp"
offset = [1]
slope = [0.5]
[[reference.terms]]
type = "sinusoid"
offset = [0]
amplitude = 2
omega = [3]
[controller]
T = 1
alpha_schedule = { initial = 1, final = 5, ramp_time = 2 }
[lookahead]
step_count = 40
[simulation]
t_final = 4
sample_period = 0.05
output_step = 0.1
)", "lti.toml");
  const auto* lti = dynamic_cast<const LtiPlant*>(file.closed_loop.plant.get());
  ASSERT_NE(lti, nullptr);
  EXPECT_EQ(lti->name(), "two-mass");
  EXPECT_EQ(lti->A()(1, 0), -2.0);
  EXPECT_EQ(lti->d()(0), 0.5);
  Vector r(1), r_dot(1);
  file.closed_loop.reference->Value(2.0, r);
  file.closed_loop.reference->Derivative(2.0, r_dot);
  EXPECT_DOUBLE_EQ(r(0), 1.0 + 0.5 * 2.0 + 2.0 * std::sin(6.0));
  EXPECT_DOUBLE_EQ(r_dot(0), 0.5 + 6.0 * std::cos(6.0));
  EXPECT_FALSE(file.constant_reference);
  EXPECT_THROW(CaseEquilibriumTarget(file), CaseFileError);  // a varying target has none
  const GainSchedule& gain = file.closed_loop.controller.gain;
  EXPECT_FALSE(gain.is_constant());
  EXPECT_EQ(gain.initial_alpha(), 1.0);
  EXPECT_EQ(gain.final_alpha(), 5.0);
  EXPECT_EQ(gain.ramp_time(), 2.0);
  EXPECT_EQ(file.closed_loop.predictor.lookahead.step_count, 40);
  EXPECT_EQ(file.closed_loop.simulation.sample_period, 0.05);
}

TEST(CaseFileTest, MemorylessPlantRunsTheFlowOnly) {
  const std::string text = R"([plant]
type = "memoryless-cubic"
c = 2
[reference]
type = "constant"
value = [3]
[controller]
alpha = 5
[simulation]
t_final = 2
[analysis]
error_window = [1, 2]
)";
  const CaseFile file = ParseCaseText(text, "cubic.toml");
  ASSERT_TRUE(file.memoryless_plant);
  EXPECT_FALSE(file.closed_loop.plant);
  const MemorylessFlowSettings settings = CaseMemorylessFlowSettings(file);
  EXPECT_EQ(settings.gain.final_alpha(), 5.0);
  EXPECT_EQ(settings.window_start, 1.0);
  ExpectError(Edit(text, "alpha = 5", "T = 1"), "controller.T", 8, 5, "memoryless");
  ExpectError(text + "[lookahead]\nname = \"rk4\"\n", "lookahead", 13, 1, "memoryless");
}

TEST(CaseFileTest, OverridesReplaceTheFilesSettings) {
  CaseOverrides overrides;
  overrides.Set("T", SettingValue::Number(0.5));
  overrides.Set("alpha", SettingValue::Number(3.0));
  overrides.Set("lookahead_integrator", SettingValue::Text("rk4"));
  overrides.Set("lookahead_steps", SettingValue::Number(7));
  overrides.Set("dt", SettingValue::Number(0.002));
  overrides.Set("preview", SettingValue::Text("t+T"));
  // rk4 reads none of the file's CVODES settings: without them the overrides replace the rest
  // (with them, see AFileKeyAnOverrideLeavesUnreadIsRefusedAtItsPosition).
  const std::string adaptive_defaults =
      Edit(kPendulum, "rtol = 1e-9\natol = 1e-11\nmax_steps = 5000\n", "");
  const CaseFile file = ApplyCaseOverrides(ParseCaseText(adaptive_defaults, "p.toml"), overrides);
  const ClosedLoopCase& c = file.closed_loop;
  EXPECT_EQ(c.predictor.horizon, 0.5);
  EXPECT_EQ(c.controller.gain.final_alpha(), 3.0);
  EXPECT_EQ(c.predictor.lookahead.name, "rk4");
  EXPECT_EQ(c.predictor.lookahead.step_count, 7);
  EXPECT_EQ(c.simulation.loop.step_size, 0.002);
  EXPECT_EQ(c.controller.preview, ControllerConfig::ReferencePreview::kAhead);
  EXPECT_EQ(CaseOverridesToJson(overrides).size(), 6u);
  EXPECT_EQ(CaseOverridesToJson(overrides).at("T"), 0.5);
  EXPECT_TRUE(CaseOverrides{}.empty());
}

// Lines of kPendulum: 2 [plant], 3 type, 4 a, 7 [reference], 14 [controller], 15 T, 16 alpha,
// 20 [loop], 21 name, 22 step_size, 30 [simulation], 31 t_final, 32 x0, 33 u0, 36 [analysis].
TEST(CaseFileTest, UnknownKeysAreRefusedAtTheKey) {
  ExpectError(Edit(kPendulum, "alpha = 8", "alhpa = 8"), "controller.alhpa", 16, 1,
              "unknown key in [controller]");
  ExpectError(Edit(kPendulum, "b = 0.25", "b = 0.25\nc = 1"), "plant.c", 6, 1, "unknown key");
  ExpectError(Edit(kPendulum, "[loop]", "[loops]"), "loops", 20, 2, "unknown key at the top");
  ExpectError(Edit(kPendulum, "max_steps = 5000", "steps = 5000"), "lookahead.steps", 28, 1,
              "the keys are: name, step_size");
  ExpectError(Edit(kPendulum, "points = 50", "point = 50"), "analysis.T_range.point", 39, 36,
              "unknown key");
}

TEST(CaseFileTest, MissingRequiredKeysAreRefusedAtTheirTable) {
  ExpectError(Edit(kPendulum, "T = 0.2\n", ""), "controller.T", 14, 1, "missing required key");
  ExpectError(Edit(kPendulum, "type = \"inverted-pendulum\"\n", ""), "plant.type", 2, 1,
              "missing required key in [plant]");
  ExpectError(Edit(kPendulum, "t_final = 12.5\n", ""), "simulation.t_final", 30, 1, "missing");
  ExpectError(Edit(kPendulum, "[reference]", "[reference_]"), "reference", 1, 1,
              "missing required key in the file");
}

TEST(CaseFileTest, WrongTypesAreRefusedAtTheValue) {
  // A wrong type gets the schema's text, as a bad value does.
  ExpectError(Edit(kPendulum, "T = 0.2", "T = \"0.2\""), "controller.T", 15, 5,
              "controller.T = \"0.2\": must be a number > 0");
  ExpectError(Edit(kPendulum, "step_size = 0.005", "step_count = 1.5"), "loop.step_count", 22,
              14, "must be an integer");
  ExpectError(Edit(kPendulum, "x0 = [0.1, -0.2]", "x0 = [0.1, true]"), "simulation.x0", 32,
              6, "simulation.x0 = [0.1, true]: must be an array of numbers");
  ExpectError(Edit(kPendulum, "preview = \"t\"", "preview = \"t+1\""), "controller.preview", 17,
              11, "controller.preview = \"t+1\": must be one of t+T, t");
  ExpectError(Edit(kPendulum, "name = \"rk4\"", "name = \"rk5\""), "loop.name", 21, 8,
              "loop.name = \"rk5\": must be one of euler, rk4");
  ExpectError(Edit(kPendulum, "a = 1.5", "a = nan"), "plant.a", 4, 5, "not a finite number");
  ExpectError(Edit(Edit(kPendulum, "[loop]", "[loop_]"), "label = \"pendulum\"",
                   "label = \"pendulum\"\nloop = 3"),
              "loop", 2, 8, "must be a table");
}

TEST(CaseFileTest, WrongDimensionsAreRefusedAtTheValue) {
  ExpectError(Edit(kPendulum, "x0 = [0.1, -0.2]", "x0 = [0.1, -0.2, 0]"), "simulation.x0", 32,
              6, "wrong dimension: 3 entries; must be 2");
  ExpectError(Edit(kPendulum, "offset = [0.5]", "offset = [0.5, 1]"), "reference.offset", 9, 10,
              "must be 1");
  ExpectError(Edit(kPendulum, "target = [0.4]", "target = [0.4, 0]"), "analysis.target", 38, 10,
              "must be 1");
  const std::string lti = R"([plant]
type = "lti"
A = [[0, 1], [0, 0]]
B = [[0], [1], [2]]
C = [[1, 0]]
[reference]
type = "constant"
value = [0]
[controller]
T = 1
[simulation]
t_final = 1
)";
  ExpectError(lti, "plant.B", 4, 5, "wrong dimension: 3 rows; must be 2");
  ExpectError(Edit(lti, "[[0, 1], [0, 0]]", "[[0, 1], [0]]"), "plant.A[1]", 3, 14,
              "wrong dimension: 1 entries; must be 2");
}

TEST(CaseFileTest, SemanticErrorsAreReportedAtTheirKey) {
  // ValidateClosedLoopCase's findings, located: an adaptive scheme with a step setting, a
  // lookahead step longer than the horizon, a window outside the run, analytic on a pendulum.
  ExpectError(Edit(kPendulum, "rtol = 1e-9", "step_size = 0.1"), "lookahead.step_size", 26, 13,
              "lookahead.step_size = 0.1: not read by this case: it is read when the lookahead "
              "integrator is fixed-step (and runs), and the case has \"cvodes-bdf\"");
  ExpectError(Edit(Edit(kPendulum, "name = \"cvodes-bdf\"", "name = \"euler\"\nstep_size = 0.5"),
                   "rtol = 1e-9\natol = 1e-11\nmax_steps = 5000\n", ""),  // euler reads none
              "lookahead.step_size", 26, 13, "step_size");
  ExpectError(Edit(kPendulum, "[2.0, 12.5]", "[2.0, 13]"), "analysis.error_window", 37, 16,
              "error_window");
  const std::string no_tolerances =
      Edit(kPendulum, "rtol = 1e-9\natol = 1e-11\nmax_steps = 5000\n", "");
  ExpectError(Edit(no_tolerances, "\"finite-difference\"", "\"analytic\""),
              "controller.derivative_method", 18, 21, "analytic");
  // With the lookahead's tolerances, which "analytic" (integrating nothing) would not read.
  ExpectError(Edit(kPendulum, "\"finite-difference\"", "\"analytic\""), "lookahead.rtol", 26, 8,
              "lookahead.rtol = 1e-09: not read by this case: it is read when the lookahead "
              "integrator is adaptive (and runs), and the case has derivative_method "
              "\"analytic\", which integrates nothing (from bad.toml:18:21, bad.toml:25:8)");
  ExpectError(Edit(kPendulum, "T = 0.2", "T = -1"), "controller.T", 15, 5,
              "controller.T = -1: must be a number > 0");
}

TEST(CaseFileTest, SyntaxErrorsAndUnreadableFiles) {
  ExpectError(Edit(kPendulum, "a = 1.5", "a = = 1.5"), "", 4, 5, "TOML syntax error");
  try {
    LoadCaseFile("/nonexistent/case.toml");
    ADD_FAILURE() << "accepted a missing file";
  } catch (const CaseFileError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("/nonexistent/case.toml: ", 0), 0u) << error.what();
  }
}

// The limits checked before anything is read or allocated beyond them.
TEST(CaseFileTest, InputLimitsAreCheckedFirst) {
  // A (T, alpha) map beyond kMaxGridPoints (100,000 x 100,000 failed later with bad_alloc).
  ExpectError(std::string(kPendulum) + "map_T = { min = 0.1, max = 1, points = 100000 }\n" +
                  "map_alpha = { min = 0.1, max = 1, points = 100000 }\n",
              "analysis.map_alpha", 41, 13, "the limit is " + std::to_string(kMaxGridPoints));
  // A text beyond kMaxCaseFileBytes.
  const std::string large = std::string(kPendulum) + "#" + std::string(kMaxCaseFileBytes, ' ');
  try {
    ParseCaseText(large, "large.toml");
    ADD_FAILURE() << "a text beyond kMaxCaseFileBytes was accepted";
  } catch (const CaseFileError& error) {
    EXPECT_NE(error.message().find("larger than the limit of " +
                                   std::to_string(kMaxCaseFileBytes) + " bytes"),
              std::string::npos)
        << error.what();
  }
}

// The file's message of LoadCaseFile(path).
std::string LoadError(const std::filesystem::path& path) {
  try {
    LoadCaseFile(path);
  } catch (const CaseFileError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(path.string() + ": ", 0), 0u) << error.what();
    return error.message();
  }
  ADD_FAILURE() << path << " was accepted";
  return "";
}

TEST(CaseFileTest, OnlyARegularFileWithinTheLimitIsRead) {
  // /dev/zero was read until bad_alloc (2.1 GB, 10 s); a directory read as an empty file.
  EXPECT_NE(LoadError("/dev/zero").find("not a regular file"), std::string::npos);
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / "lookahead_case_file_test_directory.toml";
  std::filesystem::create_directories(directory);
  EXPECT_NE(LoadError(directory).find("a directory, not a case file"), std::string::npos);
  std::filesystem::remove(directory);
  const std::filesystem::path large =
      std::filesystem::temp_directory_path() / "lookahead_case_file_test_large.toml";
  {
    std::ofstream out(large, std::ios::binary);
    out << kPendulum << '#' << std::string(kMaxCaseFileBytes, ' ');
  }
  EXPECT_NE(LoadError(large).find("larger than the limit"), std::string::npos);
  std::filesystem::remove(large);
}

// Lines of kPendulum with kVariants after "derivative_method = ..." (line 18): 19 law,
// 20 newton, 21 newton_damping, 22 [controller.input_limits], 23 lower, 24 upper, 25 gamma.
const char* const kVariants = R"(law = "feedforward"
newton = "damped"
newton_damping = 0.01
[controller.input_limits]
lower = [-2.5]
upper = 1.5
gamma = 40
)";

std::string WithVariants(const std::string& variants = kVariants) {
  return Edit(kPendulum, "derivative_method = \"finite-difference\"\n",
              "derivative_method = \"finite-difference\"\n" + variants);
}

TEST(CaseFileTest, ControllerVariantsAreRead) {
  const ClosedLoopCase c = ParseCaseText(WithVariants(), "v.toml").closed_loop;
  EXPECT_EQ(c.controller.law, ControlLaw::kFeedforward);
  EXPECT_EQ(c.controller.newton.method, NewtonStepConfig::Method::kDamped);
  EXPECT_EQ(c.controller.newton.damping, 0.01);
  EXPECT_FALSE(c.controller.newton.singular_value_cutoff);
  ASSERT_TRUE(c.controller.input_limits.has_box());
  EXPECT_EQ(c.controller.input_limits.lower, Vector::Constant(1, -2.5));
  EXPECT_EQ(c.controller.input_limits.upper, Vector::Constant(1, 1.5));  // a number: every input
  EXPECT_EQ(c.controller.input_limits.gamma, 40.0);
  EXPECT_TRUE(c.controller.input_limits.constraints.empty());

  const ClosedLoopCase pinv =
      ParseCaseText(WithVariants("newton = \"pinv\"\nnewton_cutoff = 1e-6\n"), "p.toml")
          .closed_loop;
  EXPECT_EQ(pinv.controller.law, ControlLaw::kPaper);
  EXPECT_EQ(pinv.controller.newton.method, NewtonStepConfig::Method::kPseudoInverse);
  EXPECT_EQ(pinv.controller.newton.singular_value_cutoff, 1e-6);
  EXPECT_FALSE(pinv.controller.newton.damping);
  EXPECT_FALSE(pinv.controller.input_limits.active());

  // Defaults: the paper's law, the LU step, no limits; gamma as --barrier-gamma's default.
  const ClosedLoopCase paper = ParseCaseText(kPendulum, "p.toml").closed_loop;
  EXPECT_EQ(paper.controller.law, ControlLaw::kPaper);
  EXPECT_EQ(paper.controller.newton.method, NewtonStepConfig::Method::kLu);
  EXPECT_FALSE(paper.controller.newton.damping);
  EXPECT_FALSE(paper.controller.input_limits.active());
  const ClosedLoopCase box = ParseCaseText(
      WithVariants("[controller.input_limits]\nlower = -1\nupper = [1]\n"), "b.toml")
                                 .closed_loop;
  EXPECT_EQ(box.controller.input_limits.gamma, InputLimits{}.gamma);
  EXPECT_EQ(box.controller.input_limits.lower, Vector::Constant(1, -1.0));
}

TEST(CaseFileTest, ControllerVariantsAreWrittenBackAndReadAsTheSame) {
  const CaseFile file = ParseCaseText(WithVariants(), "v.toml");
  const nlohmann::json json = CaseFileToJson(file);
  EXPECT_EQ(json.at("text"), file.text);
  const nlohmann::json& controller = json.at("controller");
  EXPECT_EQ(controller.at("law"), "feedforward");
  EXPECT_EQ(controller.at("newton"), "damped");
  EXPECT_EQ(controller.at("newton_damping"), 0.01);
  EXPECT_FALSE(controller.contains("newton_cutoff"));
  EXPECT_EQ(controller.at("input_limits").at("lower"), nlohmann::json::array({-2.5}));
  EXPECT_EQ(controller.at("input_limits").at("upper"), nlohmann::json::array({1.5}));
  EXPECT_EQ(controller.at("input_limits").at("gamma"), 40.0);

  // The JSON written as [controller] keys (numbers printed to round-trip) reads back as the
  // same settings.
  std::string keys;
  for (const auto& [key, value] : controller.items()) {
    if (key != "input_limits") keys += key + " = " + value.dump() + "\n";
  }
  const nlohmann::json& box = controller.at("input_limits");
  keys += "[controller.input_limits]\nlower = " + box.at("lower").dump() + "\nupper = " +
          box.at("upper").dump() + "\ngamma = " + box.at("gamma").dump() + "\n";
  const ClosedLoopCase again = ParseCaseText(WithVariants(keys), "again.toml").closed_loop;
  EXPECT_EQ(CaseFileToJson(ParseCaseText(WithVariants(keys), "again.toml")).at("controller"),
            controller);
  EXPECT_EQ(again.controller.law, file.closed_loop.controller.law);
  EXPECT_EQ(again.controller.newton.method, file.closed_loop.controller.newton.method);
  EXPECT_EQ(again.controller.newton.damping, file.closed_loop.controller.newton.damping);
  EXPECT_EQ(again.controller.input_limits.lower, file.closed_loop.controller.input_limits.lower);
  EXPECT_EQ(again.controller.input_limits.upper, file.closed_loop.controller.input_limits.upper);
  EXPECT_EQ(again.controller.input_limits.gamma, file.closed_loop.controller.input_limits.gamma);

  // The paper's case writes the defaults only.
  EXPECT_EQ(CaseFileToJson(ParseCaseText(kPendulum, "p.toml")).at("controller"),
            (nlohmann::json{{"law", "paper"}, {"newton", "lu"}}));
}

TEST(CaseFileTest, BadControllerVariantsAreRefusedAtTheirKey) {
  ExpectError(WithVariants("law = \"enhanced\"\n"), "controller.law", 19, 7,
              "controller.law = \"enhanced\": must be one of paper, feedforward");
  ExpectError(WithVariants("newton = \"qr\"\n"), "controller.newton", 19, 10,
              "controller.newton = \"qr\": must be one of lu, damped, pinv");
  ExpectError(WithVariants("law = 1\n"), "controller.law", 19, 7,
              "controller.law = 1: must be one of paper, feedforward");
  // A damping or cut-off the Newton step does not read: refused, never ignored.
  ExpectError(WithVariants("newton_damping = 0.1\n"), "controller.newton_damping", 19, 18,
              "controller.newton_damping = 0.1: not read by this case: it is read when "
              "controller.newton = \"damped\", and the case has \"lu\"; drop it or change that");
  ExpectError(WithVariants("newton = \"pinv\"\nnewton_damping = 0.1\n"),
              "controller.newton_damping", 20, 18,
              "it is read when controller.newton = \"damped\", and the case has \"pinv\" "
              "(from bad.toml:19:10)");
  ExpectError(WithVariants("newton = \"damped\"\nnewton_cutoff = 0.1\n"),
              "controller.newton_cutoff", 20, 17,
              "it is read when controller.newton = \"pinv\", and the case has \"damped\"");
  ExpectError(Edit(WithVariants(), "newton_damping = 0.01", "newton_damping = 0"),
              "controller.newton_damping", 21, 18,
              "controller.newton_damping = 0: must be a number > 0");
  ExpectError(WithVariants("newton = \"pinv\"\nnewton_cutoff = 1\n"),
              "controller.newton_cutoff", 20, 17,
              "controller.newton_cutoff = 1: must be a number in (0, 1)");
  // Input limits: dimension, order, gamma, unknown and missing keys.
  ExpectError(Edit(WithVariants(), "lower = [-2.5]", "lower = [-2.5, 0]"),
              "controller.input_limits.lower", 23, 9, "wrong dimension: 2 entries; must be 1");
  ExpectError(Edit(WithVariants(), "upper = 1.5", "upper = -3"),
              "controller.input_limits.upper", 24, 9, "upper[0] = -3 must be > lower[0] = -2.5");
  ExpectError(Edit(WithVariants(), "gamma = 40", "gamma = -1"),
              "controller.input_limits.gamma", 25, 9,
              "controller.input_limits.gamma = -1: must be a number > 0");
  ExpectError(Edit(WithVariants(), "gamma = 40", "gama = 40"), "controller.input_limits.gama",
              25, 1, "the keys are: lower, upper, gamma");
  ExpectError(Edit(WithVariants(), "upper = 1.5\n", ""), "controller.input_limits.upper", 22, 1,
              "missing required key");
  ExpectError(Edit(WithVariants(), "lower = [-2.5]", "lower = [nan]"),
              "controller.input_limits.lower", 23, 9,
              "controller.input_limits.lower = [nan]: must be a number or an array of numbers");
}

TEST(CaseFileTest, MemorylessPlantsRefuseTheControllerVariants) {
  const std::string memoryless = R"([plant]
type = "memoryless-cubic"
[reference]
type = "constant"
value = [1]
[controller]
alpha = 2
law = "feedforward"
[simulation]
t_final = 1
)";
  ExpectError(memoryless, "controller.law", 8, 7, "no lookahead");
  ExpectError(Edit(memoryless, "law = \"feedforward\"", "[controller.input_limits]\nlower = -1\nupper = 1"),
              "controller.input_limits", 8, 1, "not a setting of this case");
}

// The message of the refusal of ApplyCaseOverrides(file, overrides); "" when accepted.
std::string OverrideRefusal(const CaseFile& file, const CaseOverrides& overrides) {
  try {
    ApplyCaseOverrides(file, overrides);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(CaseFileTest, AFileKeyAnOverrideLeavesUnreadIsRefusedAtItsPosition) {
  // A new integrator name replaces the file's settings of the old scheme: --lookahead-integrator
  // rk4 over [lookahead] rtol (line 26) drops the tolerance, cvodes-bdf over step_count the
  // step count; the overrides record the name.
  const CaseFile pendulum = ParseCaseText(kPendulum, "p.toml");
  CaseOverrides rk4;
  rk4.Set("lookahead_integrator", SettingValue::Text("rk4"), "--lookahead-integrator");
  EXPECT_EQ(OverrideRefusal(pendulum, rk4), "");
  EXPECT_EQ(ApplyCaseOverrides(pendulum, rk4).closed_loop.predictor.lookahead.rtol,
            IntegratorConfig{}.rtol);
  const CaseFile steps = ParseCaseText(
      Edit(kPendulum, "name = \"cvodes-bdf\"\nrtol = 1e-9\natol = 1e-11\nmax_steps = 5000",
           "name = \"rk4\"\nstep_count = 20"),
      "s.toml");
  CaseOverrides bdf;
  bdf.Set("lookahead_integrator", SettingValue::Text("cvodes-bdf"), "--lookahead-integrator");
  EXPECT_EQ(OverrideRefusal(steps, bdf), "");
  EXPECT_FALSE(ApplyCaseOverrides(steps, bdf).closed_loop.predictor.lookahead.step_count);
  // --newton lu over controller.newton_damping (line 21 of the variants' file).
  const CaseFile damped = ParseCaseText(WithVariants(), "v.toml");
  CaseOverrides lu;
  lu.Set("newton", SettingValue::Text("lu"), "--newton");
  EXPECT_NE(OverrideRefusal(damped, lu).find("v.toml:21:18: controller.newton_damping = 0.01: "
                                            "not read by this case"),
            std::string::npos)
      << OverrideRefusal(damped, lu);
  EXPECT_NE(OverrideRefusal(damped, lu).find("(from --newton)"), std::string::npos);
  // An override of the same setting replaces the file's, which is then not refused.
  CaseOverrides damping;
  damping.Set("newton", SettingValue::Text("lu"), "--newton");
  damping.Set("newton_damping", SettingValue::Number(0.1), "--newton-damping");
  EXPECT_NE(OverrideRefusal(damped, damping).find("--newton-damping: controller.newton_damping = "
                                                 "0.1: not read"),
            std::string::npos)
      << OverrideRefusal(damped, damping);
  CaseOverrides still_damped;
  still_damped.Set("newton", SettingValue::Text("damped"), "--newton");
  EXPECT_EQ(OverrideRefusal(damped, still_damped), "");
}

TEST(CaseFileTest, TheFilesSettingsAreRecordedWithTheirPositions) {
  const CaseFile file = ParseCaseText(kPendulum, "p.toml");
  std::vector<std::string> names;
  for (const GivenSetting& g : file.settings) {
    EXPECT_EQ(g.layer, 0);
    names.push_back(g.setting->name);
    if (g.setting->name == "alpha") {
      EXPECT_EQ(g.origin, "p.toml:16:9");
      EXPECT_EQ(g.value.number, 8.0);
    }
  }
  // Schema order; the analyses' own keys (target, T_range) are no settings.
  EXPECT_EQ(names, (std::vector<std::string>{
                       "T", "alpha", "preview", "derivative_method", "loop_integrator",
                       "loop_step_size", "lookahead_integrator", "lookahead_rtol",
                       "lookahead_atol", "lookahead_max_steps", "t_final", "output_step", "x0",
                       "u0", "error_window"}));
}

TEST(CaseFileTest, AWrongTypeGetsTheSchemasText) {
  try {
    ParseCaseText(Edit(kPendulum, "alpha = 8", "alpha = \"abc\""), "bad.toml");
    ADD_FAILURE() << "accepted";
  } catch (const CaseFileError& error) {
    EXPECT_EQ(std::string(error.what()),
              "bad.toml:16:9: controller.alpha = \"abc\": must be a number > 0");
    EXPECT_EQ(error.key(), "controller.alpha");
  }
  ExpectError(Edit(kPendulum, "alpha = 8", "alpha = -1"), "controller.alpha", 16, 9,
              "controller.alpha = -1: must be a number > 0");
  ExpectError(Edit(kPendulum, "max_steps = 5000", "max_steps = true"), "lookahead.max_steps", 28,
              13, "lookahead.max_steps = true: must be an integer >= 1 and <= 1000000000");
  ExpectError(Edit(kPendulum, "x0 = [0.1, -0.2]", "x0 = 0.1"), "simulation.x0", 32, 6,
              "simulation.x0 = 0.1: must be an array of numbers");
  ExpectError(Edit(kPendulum, "alpha = 8", "alpha_schedule = 2"), "controller.alpha_schedule", 16,
              18, "must be a table of numbers {initial, final, ramp_time}");
  ExpectError(Edit(kPendulum, "max_steps = 5000", "sensitivity_error_control = 1"),
              "lookahead.sensitivity_error_control", 28, 29, "= 1: must be true or false");
}

// Settings of the file that exclude each other, a schedule its apply function refuses, a table
// setting with a missing or unknown field: refused at the key.
TEST(CaseFileTest, ExcludedPairsAndAppliedValuesAreRefusedAtTheKey) {
  ExpectError(Edit(kPendulum, "alpha = 8",
                   "alpha = 8\nalpha_schedule = { initial = 1, final = 8, ramp_time = 2 }"),
              "controller.alpha_schedule", 17, 18,
              "given with controller.alpha = 8 (bad.toml:16:9); give one, not both");
  ExpectError(Edit(kPendulum, "step_size = 0.005", "step_size = 0.005\nstep_count = 2"),
              "loop.step_count", 23, 14,
              "given with loop.step_size = 0.005 (bad.toml:22:13); give one, not both");
  ExpectError(Edit(kPendulum, "alpha = 8",
                   "alpha_schedule = { initial = 0, final = 8, ramp_time = 2 }"),
              "controller.alpha_schedule", 16, 18, "alpha0 = 0");
  ExpectError(Edit(kPendulum, "alpha = 8", "alpha_schedule = { initial = 1, final = 8 }"),
              "controller.alpha_schedule.ramp_time", 16, 18, "missing required key");
  ExpectError(Edit(kPendulum, "alpha = 8",
                   "alpha_schedule = { initial = 1, final = 8, ramp_time = 2, slope = 1 }"),
              "controller.alpha_schedule.slope", 16, 59, "the keys are: initial, final, ramp_time");
  // A step count replaces the paper's default step size rather than joining it.
  const CaseFile counted =
      ParseCaseText(Edit(kPendulum, "step_size = 0.005", "step_count = 4"), "c.toml");
  EXPECT_EQ(counted.closed_loop.simulation.loop.step_count, 4);
  EXPECT_FALSE(counted.closed_loop.simulation.loop.step_size.has_value());
}

// The vector settings' sizes come from the plant the file describes: a user's LTI plant with 3
// states and 2 inputs (no shipped plant has these), x0 of 3, u0 and the box of 2 (a number
// filling the box's bound for every input).
TEST(CaseFileTest, VectorSettingsHaveThePlantsDimensions) {
  const std::string text = R"([plant]
type = "lti"
A = [[0, 1, 0], [0, 0, 1], [-1, -2, -3]]
B = [[0, 0], [1, 0], [0, 1]]
C = [[1, 0, 0], [0, 1, 0]]
[reference]
type = "constant"
value = [0.5, 0]
[controller]
T = 0.5
newton = "damped"
[controller.input_limits]
lower = -3
upper = [3, 4]
[simulation]
t_final = 2
x0 = [0.1, 0, 0]
u0 = [0.5, -0.5]
)";
  const ClosedLoopCase c = ParseCaseText(text, "user.toml").closed_loop;
  EXPECT_EQ(c.x0, Vector::Constant(3, 0.0) + Vector::Unit(3, 0) * 0.1);
  EXPECT_EQ(c.u0.size(), 2);
  EXPECT_EQ(c.controller.input_limits.lower, Vector::Constant(2, -3.0));
  EXPECT_EQ(c.controller.input_limits.upper(1), 4.0);
  EXPECT_EQ(c.controller.newton.method, NewtonStepConfig::Method::kDamped);
  ExpectError(Edit(text, "x0 = [0.1, 0, 0]", "x0 = [0.1, 0]"), "simulation.x0", 17, 6,
              "simulation.x0 = [0.1, 0]: wrong dimension: 2 entries; must be 3");
  ExpectError(Edit(text, "u0 = [0.5, -0.5]", "u0 = 0.5"), "simulation.u0", 18, 6,
              "simulation.u0 = 0.5: must be an array of numbers");
  ExpectError(Edit(text, "upper = [3, 4]", "upper = [3, 4, 5]"), "controller.input_limits.upper",
              14, 9, "wrong dimension: 3 entries; must be 2");
  ExpectError(Edit(text, "u0 = [0.5, -0.5]", "u0 = [0.5, -3.5]"), "simulation.u0", 18, 6,
              "u0[1]");  // outside the box: ValidateClosedLoopCase, at the key
}

}  // namespace
}  // namespace lookahead
