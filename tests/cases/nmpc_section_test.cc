// Case files of controller.kind = "nmpc": the [nmpc] table and the box read into NmpcOptions,
// and every bad key refused with FILE:LINE:COLUMN and the key.
#include <string>

#include <gtest/gtest.h>

#include "lookahead/cases/case_file.h"

namespace lookahead {
namespace {

// Line numbers below count from 1 at "[plant]".
const char* const kNmpcCaseText = R"([plant]
type = "inverted-pendulum"
[reference]
type = "constant"
value = [0.5]
[controller]
kind = "nmpc"
[controller.input_limits]
lower = -2
upper = 2
[nmpc]
horizon_steps = 8
Q = 50
R = [0.1]
terminal_weight = 2
max_iterations = 30
tolerance = 1e-7
time_budget = 0.5
hessian = "gauss-newton"
warm_start = false
accept_iteration_limit = true
[lookahead]
name = "rk4"
step_count = 5
[simulation]
t_final = 2
sample_period = 0.05
output_step = 0.05
)";

std::string EditNmpcCase(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void ExpectNmpcCaseError(const std::string& text, const std::string& key, int line, int column,
                         const std::string& words) {
  try {
    ParseCaseText(text, "nmpc.toml");
    ADD_FAILURE() << "accepted; expected an error at " << key;
  } catch (const CaseFileError& error) {
    EXPECT_EQ(error.key(), key) << error.what();
    EXPECT_EQ(error.position().line, line) << error.what();
    EXPECT_EQ(error.position().column, column) << error.what();
    EXPECT_NE(error.message().find(words), std::string::npos) << error.what();
    const std::string prefix = "nmpc.toml:" + std::to_string(line) + ":" +
                               std::to_string(column) + ": " + key + ": ";
    EXPECT_EQ(std::string(error.what()).rfind(prefix, 0), 0u) << error.what();
  }
}

TEST(NmpcSectionTest, EveryKeyIsRead) {
  const CaseFile file = ParseCaseText(kNmpcCaseText, "nmpc.toml");
  ASSERT_TRUE(file.is_nmpc());
  const NmpcOptions& o = file.nmpc;
  EXPECT_EQ(o.horizon_steps, 8);
  EXPECT_EQ(o.output_weight.size(), 1);
  EXPECT_EQ(o.output_weight(0), 50.0);
  EXPECT_EQ(o.input_change_weight(0), 0.1);
  EXPECT_EQ(o.terminal_weight, 2.0);
  EXPECT_EQ(o.max_iterations, 30);
  EXPECT_EQ(o.tolerance, 1e-7);
  EXPECT_EQ(o.time_budget, 0.5);
  EXPECT_EQ(o.hessian, "gauss-newton");
  EXPECT_FALSE(o.warm_start);
  EXPECT_TRUE(o.accept_iteration_limit);
  EXPECT_EQ(o.input_lower(0), -2.0);
  EXPECT_EQ(o.input_upper(0), 2.0);
  EXPECT_EQ(file.closed_loop.predictor.lookahead.name, "rk4");
  EXPECT_EQ(*file.closed_loop.simulation.sample_period, 0.05);
  const nlohmann::json json = CaseFileToJson(file);
  EXPECT_EQ(json.at("controller").at("kind"), "nmpc");
  EXPECT_EQ(json.at("nmpc").at("horizon_steps"), 8);
  EXPECT_EQ(json.at("nmpc").at("time_budget"), 0.5);
}

TEST(NmpcSectionTest, DefaultsWithoutTheTable) {
  std::string text = kNmpcCaseText;
  text = text.substr(0, text.find("[nmpc]")) + text.substr(text.find("[lookahead]"));
  const CaseFile file = ParseCaseText(text, "nmpc.toml");
  const NmpcOptions defaults;
  EXPECT_EQ(file.nmpc.horizon_steps, defaults.horizon_steps);
  EXPECT_EQ(file.nmpc.hessian, defaults.hessian);
  EXPECT_EQ(file.nmpc.output_weight.size(), 0);
}

TEST(NmpcSectionTest, BadKeysAreRefusedAtTheirKey) {
  const std::string text = kNmpcCaseText;
  ExpectNmpcCaseError(EditNmpcCase(text, "kind = \"nmpc\"", "kind = \"nmpc\"\nT = 1"),
                      "controller.T", 8, 5, "not a setting of this case");
  ExpectNmpcCaseError(EditNmpcCase(text, "kind = \"nmpc\"", "kind = \"mpc\""), "controller.kind",
                      7, 8, "is not one of newton-flow, nmpc");
  ExpectNmpcCaseError(EditNmpcCase(text, "upper = 2", "upper = 2\ngamma = 20"),
                      "controller.input_limits.gamma", 11, 9, "no barrier");
  ExpectNmpcCaseError(EditNmpcCase(text, "upper = 2", "upper = -3"),
                      "controller.input_limits.upper", 10, 9, "must be > lower[0] = -2");
  ExpectNmpcCaseError(EditNmpcCase(text, "horizon_steps = 8", "horizon_steps = 0"),
                      "nmpc.horizon_steps", 12, 17, "0");
  ExpectNmpcCaseError(EditNmpcCase(text, "Q = 50", "Q = [1, 2]"), "nmpc.Q", 13, 5,
                      "wrong dimension");
  ExpectNmpcCaseError(EditNmpcCase(text, "R = [0.1]", "R = -1"), "nmpc.R", 14, 5,
                      "R[0] = -1; must be >= 0");
  ExpectNmpcCaseError(EditNmpcCase(text, "tolerance = 1e-7", "tolerance = 0"), "nmpc.tolerance",
                      17, 13, "must be > 0");
  ExpectNmpcCaseError(EditNmpcCase(text, "time_budget = 0.5", "time_budget = -1"),
                      "nmpc.time_budget", 18, 15, "must be > 0");
  ExpectNmpcCaseError(EditNmpcCase(text, "\"gauss-newton\"", "\"newton\""), "nmpc.hessian", 19,
                      11, "is not one of limited-memory, gauss-newton, exact");
  ExpectNmpcCaseError(EditNmpcCase(text, "warm_start = false", "warmstart = false"),
                      "nmpc.warmstart", 20, 1, "unknown key");
  ExpectNmpcCaseError(EditNmpcCase(text, "name = \"rk4\"\nstep_count = 5", "name = \"cvodes-bdf\""),
                      "lookahead.name", 23, 8, "fixed-step");
  ExpectNmpcCaseError(EditNmpcCase(text, "sample_period = 0.05\n", ""), "simulation.sample_period",
                      25, 1, "missing required key");
  // The exact Hessian: a plant without second derivatives, or a scheme without the recursion.
  const std::string exact = EditNmpcCase(text, "\"gauss-newton\"", "\"exact\"");
  std::string unicycle =
      EditNmpcCase(exact, "\"inverted-pendulum\"", "\"unicycle-point-ahead\"");
  unicycle = EditNmpcCase(EditNmpcCase(unicycle, "[0.5]", "[0.5, 0.5]"), "[0.1]", "0.1");
  ExpectNmpcCaseError(unicycle, "nmpc.hessian", 19, 11, "has none");
  ExpectNmpcCaseError(EditNmpcCase(exact, "name = \"rk4\"", "name = \"odeint-rk4\""),
                      "lookahead.name", 23, 8, "needs euler or rk4");
}

TEST(NmpcSectionTest, NewtonFlowCasesRefuseTheNmpcTable) {
  std::string text = EditNmpcCase(kNmpcCaseText, "kind = \"nmpc\"", "kind = \"newton-flow\"\nT = 1");
  text = EditNmpcCase(text, "lower = -2\nupper = 2", "lower = -2\nupper = 2\ngamma = 20");
  ExpectNmpcCaseError(text, "nmpc", 13, 1, "not a setting of this case");
  // Without [nmpc], the same file is a Newton-flow case with the barrier's box.
  text = text.substr(0, text.find("[nmpc]")) + text.substr(text.find("[lookahead]"));
  const CaseFile file = ParseCaseText(text, "nmpc.toml");
  EXPECT_FALSE(file.is_nmpc());
  EXPECT_EQ(file.closed_loop.predictor.horizon, 1.0);
  EXPECT_TRUE(file.closed_loop.controller.input_limits.has_box());
}

}  // namespace
}  // namespace lookahead
