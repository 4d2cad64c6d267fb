// Every refusal of an expression plant or reference: ExpressionError (a std::invalid_argument)
// naming the field, the entry and the offending symbol, in the message as well.
#include "lookahead/expression/expression_error.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/expression/expression_limits.h"
#include "lookahead/expression/expression_plant.h"
#include "lookahead/expression/expression_reference.h"
#include "test_utilities/expression_pendulum_spec.h"

namespace lookahead {
namespace {

// One bad spec: the change to the pendulum and what the error must name.
struct PlantRefusal {
  std::string label;
  std::function<void(ExpressionPlantSpec&)> change;
  std::string field;
  int index;
  std::string symbol;
  std::string message_part;  // besides field[index] and the symbol
};

// "x1 + u1" inside `depth` parentheses.
std::string NestedText(int depth) {
  return std::string(static_cast<std::size_t>(depth), '(') + "x1 + u1" +
         std::string(static_cast<std::size_t>(depth), ')');
}

// A spec of `count` states x0, x1, ... (x_i' = x_{i+1} - x_i + u1, y = x0).
void SetStates(ExpressionPlantSpec& spec, int count) {
  spec.states.clear();
  spec.f.clear();
  for (int i = 0; i < count; ++i) {
    spec.states.push_back("x" + std::to_string(i));
    spec.f.push_back("x" + std::to_string((i + 1) % count) + " - x" + std::to_string(i) + " + u1");
  }
  spec.h = {"x0"};
}

std::vector<PlantRefusal> PlantRefusals() {
  using S = ExpressionPlantSpec;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  return {
      {"undefined_symbol", [](S& s) { s.f[1] = "a*sin(x1) - w*x2 + u1"; }, "f", 1, "w",
       "undefined symbol 'w'"},
      {"undefined_function", [](S& s) { s.f[0] = "x2 + foo(x1)"; }, "f", 0, "foo",
       "unknown function 'foo'"},
      {"function_without_evaluator", [](S& s) { s.f[0] = "zeta(x1)"; }, "f", 0, "zeta",
       "unknown function 'zeta'"},
      {"time_in_a_plant", [](S& s) { s.f[1] = "a*sin(x1) + t"; }, "f", 1, "t",
       "undefined symbol 't'"},
      {"input_in_h", [](S& s) { s.h[0] = "x1 + u1"; }, "h", 0, "u1", "is an input"},
      {"state_named_twice", [](S& s) { s.states = {"x1", "x1"}; }, "states", 1, "x1",
       "used twice (also states[0])"},
      {"parameter_named_like_an_input", [](S& s) { s.parameters[1].first = "u1"; },
       "parameters", 1, "u1", "used twice (also inputs[0])"},
      {"state_named_like_a_function", [](S& s) { s.states[0] = "sin"; }, "states", 0, "sin",
       "collides with the function sin"},
      {"input_named_like_a_ginac_function", [](S& s) { s.inputs[0] = "tgamma"; }, "inputs", 0,
       "tgamma", "collides with the function tgamma"},
      {"parameter_named_like_a_muparser_function", [](S& s) { s.parameters[0].first = "log10"; },
       "parameters", 0, "log10", "collides with the function log10"},
      {"parameter_named_like_a_constant", [](S& s) { s.parameters[0].first = "Pi"; },
       "parameters", 0, "Pi", "collides with the constant Pi"},
      {"parameter_named_t", [](S& s) { s.parameters[0].first = "t"; }, "parameters", 0, "t",
       "reserved for time"},
      {"name_not_an_identifier", [](S& s) { s.states[1] = "2x"; }, "states", 1, "2x",
       "not a name"},
      {"name_with_a_space", [](S& s) { s.inputs[0] = "u 1"; }, "inputs", 0, "u 1", "not a name"},
      {"nan_parameter", [nan](S& s) { s.parameters[1].second = nan; }, "parameters", 1, "b",
       "not finite"},
      {"infinite_parameter", [inf](S& s) { s.parameters[0].second = -inf; }, "parameters", 0,
       "a", "not finite"},
      {"f_too_short", [](S& s) { s.f.pop_back(); }, "f", -1, "", "has 1 entries; must have 2"},
      {"f_too_long", [](S& s) { s.f.push_back("x1"); }, "f", -1, "", "has 3 entries; must have 2"},
      {"no_states", [](S& s) { s.states.clear(); s.f.clear(); }, "states", -1, "", "no states"},
      {"no_inputs", [](S& s) { s.inputs.clear(); s.f[1] = "x1"; }, "inputs", -1, "",
       "no inputs"},
      {"no_outputs", [](S& s) { s.h.clear(); }, "h", -1, "", "no entries"},
      {"unbalanced_parenthesis", [](S& s) { s.f[1] = "a*sin(x1 - b*x2"; }, "f", 1, "",
       "syntax error"},
      {"two_operators", [](S& s) { s.f[0] = "x2 +* x1"; }, "f", 0, "", "syntax error"},
      {"empty_expression", [](S& s) { s.h[0] = ""; }, "h", 0, "", "syntax error"},
      {"list_not_expression", [](S& s) { s.f[0] = "{x1, x2}"; }, "f", 0, "", "a list"},
      {"division_by_zero", [](S& s) { s.f[0] = "x2/0"; }, "f", 0, "", "division"},
      {"division_by_a_difference_of_equals", [](S& s) { s.f[1] = "u1/(x1 - x1)"; }, "f", 1, "",
       "division"},
      {"division_by_zero_after_expansion",
       [](S& s) { s.f[1] = "u1/((x1 + 1)^2 - x1^2 - 2*x1 - 1)"; }, "f", 1, "",
       "identically zero"},
      {"division_by_zero_with_the_parameter_values",
       [](S& s) { s.f[1] = "u1/(a - 1) + x2"; }, "f", 1, "", "identically zero"},
      {"unknown_evaluator", [](S& s) { s.evaluator = "llvm"; }, "evaluator", -1, "llvm",
       "unknown evaluator 'llvm'"},
      {"complex_number", [](S& s) { s.f[0] = "x2 + I*x1"; }, "f", 0, "I", "complex"},
      // Input limits, checked before GiNaC's recursive parser sees the text (10,000 deep
      // crashed the process with a stack overflow) or a Jacobian of n^2 entries is made.
      {"nested_one_beyond_the_limit",
       [](S& s) { s.f[1] = NestedText(kMaxExpressionNesting + 1); }, "f", 1, "",
       "the limit is " + std::to_string(kMaxExpressionNesting)},
      {"nested_ten_thousand_deep", [](S& s) { s.f[1] = NestedText(10000); }, "f", 1, "",
       "nested 10000 deep"},
      {"unary_signs_nested", [](S& s) { s.h[0] = std::string(10000, '-') + "x1"; }, "h", 0, "",
       "nested 10000 deep"},
      {"calls_nested", [](S& s) {
         s.f[0] = "";
         for (int i = 0; i < 10000; ++i) s.f[0] += "sin(";
         s.f[0] += "x1" + std::string(10000, ')');
       }, "f", 0, "", "nested 10000 deep"},
      {"states_beyond_the_limit", [](S& s) { SetStates(s, kMaxExpressionDimension + 1); },
       "states", -1, "", "the limit is " + std::to_string(kMaxExpressionDimension)},
      {"inputs_beyond_the_limit",
       [](S& s) {
         s.inputs.clear();
         for (int j = 0; j <= kMaxExpressionDimension; ++j) s.inputs.push_back("u" + std::to_string(j + 1));
       },
       "inputs", -1, "", "the limit is " + std::to_string(kMaxExpressionDimension)},
      {"outputs_beyond_the_limit",
       [](S& s) { s.h.assign(static_cast<std::size_t>(kMaxExpressionDimension) + 1, "x1"); },
       "h", -1, "", "the limit is " + std::to_string(kMaxExpressionDimension)},
      {"number_beyond_the_doubles", [](S& s) { s.f[0] = "x2 + 1e400*x1"; }, "f", 0, "",
       "beyond the range of doubles"},
      {"number_below_the_normal_doubles", [](S& s) { s.f[1] = "1e-320*sin(x1) + u1"; }, "f", 1,
       "", "below the normal doubles"},
  };
}

class ExpressionPlantRefusalTest : public ::testing::TestWithParam<PlantRefusal> {};

TEST_P(ExpressionPlantRefusalTest, NamesFieldIndexAndSymbol) {
  const PlantRefusal& refusal = GetParam();
  ExpressionPlantSpec spec = test::PendulumSpec(1.0, 0.2);
  refusal.change(spec);
  try {
    MakeExpressionPlant(spec);
    FAIL() << "accepted";
  } catch (const ExpressionError& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.field(), refusal.field) << message;
    EXPECT_EQ(error.index(), refusal.index) << message;
    EXPECT_EQ(error.symbol(), refusal.symbol) << message;
    EXPECT_EQ(message.rfind("Invalid expression plant: ", 0), 0u) << message;
    const std::string where = refusal.index >= 0
                                  ? refusal.field + "[" + std::to_string(refusal.index) + "]"
                                  : refusal.field + ":";
    EXPECT_NE(message.find(where), std::string::npos) << message;
    EXPECT_NE(message.find(refusal.message_part), std::string::npos) << message;
    if (!refusal.symbol.empty()) {
      EXPECT_NE(message.find(refusal.symbol), std::string::npos) << message;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRefusal, ExpressionPlantRefusalTest,
                         ::testing::ValuesIn(PlantRefusals()),
                         [](const ::testing::TestParamInfo<PlantRefusal>& info) {
                           return info.param.label;
                         });

TEST(ExpressionErrorTest, IsAnInvalidArgumentSoEveryHandlerMapsItToExitTwo) {
  ExpressionPlantSpec spec = test::PendulumSpec(1.0, 0.2);
  spec.f[0] = "x2 + w";
  EXPECT_THROW(MakeExpressionPlant(spec), std::invalid_argument);
  const ExpressionError error("message", "f", 0, "w");
  EXPECT_STREQ(error.what(), "message");
}

TEST(ExpressionErrorTest, AcceptedSpecsAreNotRefused) {
  // The near misses of the refusals above: a division that is not identically zero, a name
  // that only starts like a function, numbers with exponents, comments, Pi.
  ExpressionPlantSpec spec = test::PendulumSpec(1.0, 0.2);
  spec.parameters.emplace_back("sinus", 2.0);
  spec.f[1] = "u1/(x1 - x2 + 1e-3) + sinus*1.5E+2*Pi # a comment";
  spec.h[0] = "x1/(a - 2)";
  EXPECT_NO_THROW(MakeExpressionPlant(spec));
}

TEST(ExpressionErrorTest, NestingAtTheLimitAndTheLimitsItselfAreAccepted) {
  ExpressionPlantSpec spec = test::PendulumSpec(1.0, 0.2);
  spec.f[1] = NestedText(kMaxExpressionNesting);
  EXPECT_NO_THROW(MakeExpressionPlant(spec));
  SetStates(spec, 50);
  EXPECT_NO_THROW(MakeExpressionPlant(spec));
}

TEST(ExpressionErrorTest, SubnormalParametersAreUsedExactly) {
  // CLN's floats have no subnormals: GiNaC gets the parameter's exact rational, and the
  // evaluators its double, as given.
  const double a = 7.0 * std::numeric_limits<double>::denorm_min();
  ExpressionPlantSpec spec = test::PendulumSpec(a, 0.2);
  spec.f[1] = "a*x1 + u1";
  const auto plant = MakeExpressionPlant(spec);
  Vector xdot(2);
  plant->Dynamics(0.0, Vector::Constant(2, 1.0), Vector::Zero(1), xdot);
  EXPECT_EQ(xdot(1), a);
  spec.f[1] = "u1/(a - b)";  // not identically zero with the parameters' values
  EXPECT_NO_THROW(MakeExpressionPlant(spec));
}

struct ReferenceRefusal {
  std::string label;
  ExpressionReferenceSpec spec;
  std::string field;
  int index;
  std::string symbol;
  std::string message_part;
};

std::vector<ReferenceRefusal> ReferenceRefusals() {
  return {
      {"undefined_symbol", {{"sin(t)", "t + x"}, {}}, "r", 1, "x", "undefined symbol 'x'"},
      {"no_expression", {{}, {}}, "r", -1, "", "no expressions"},
      {"parameter_named_t", {{"t"}, {{"t", 1.0}}}, "parameters", 0, "t", "reserved for time"},
      {"parameter_named_twice", {{"c*t"}, {{"c", 1.0}, {"c", 2.0}}}, "parameters", 1, "c",
       "used twice"},
      {"parameter_named_like_a_function", {{"t"}, {{"exp", 1.0}}}, "parameters", 0, "exp",
       "collides with the function exp"},
      {"non_finite_parameter", {{"c*t"}, {{"c", std::numeric_limits<double>::infinity()}}},
       "parameters", 0, "c", "not finite"},
      {"syntax_error", {{"sin(t"}, {}}, "r", 0, "", "syntax error"},
      {"division_by_zero", {{"1/(t - t)"}, {}}, "r", 0, "", "division"},
      {"nested_too_deep", {{std::string(10000, '(') + "t" + std::string(10000, ')')}, {}}, "r",
       0, "", "nested 10000 deep"},
      {"entries_beyond_the_limit",
       {std::vector<std::string>(static_cast<std::size_t>(kMaxExpressionDimension) + 1, "t"), {}},
       "r", -1, "", "the limit is " + std::to_string(kMaxExpressionDimension)},
  };
}

class ExpressionReferenceRefusalTest : public ::testing::TestWithParam<ReferenceRefusal> {};

TEST_P(ExpressionReferenceRefusalTest, NamesFieldIndexAndSymbol) {
  const ReferenceRefusal& refusal = GetParam();
  try {
    MakeExpressionReference(refusal.spec);
    FAIL() << "accepted";
  } catch (const ExpressionError& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.field(), refusal.field) << message;
    EXPECT_EQ(error.index(), refusal.index) << message;
    EXPECT_EQ(error.symbol(), refusal.symbol) << message;
    EXPECT_EQ(message.rfind("Invalid expression reference: ", 0), 0u) << message;
    EXPECT_NE(message.find(refusal.message_part), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRefusal, ExpressionReferenceRefusalTest,
                         ::testing::ValuesIn(ReferenceRefusals()),
                         [](const ::testing::TestParamInfo<ReferenceRefusal>& info) {
                           return info.param.label;
                         });

}  // namespace
}  // namespace lookahead
