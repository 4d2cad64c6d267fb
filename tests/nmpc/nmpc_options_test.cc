// NmpcOptions: every bad field refused by name with its value.

#include "lookahead/nmpc/nmpc_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "test_utilities/expect_invalid_argument.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

using test::V;

TEST(NmpcOptionsTest, DefaultsAreValid) {
  EXPECT_NO_THROW(ValidateNmpcOptions(NmpcOptions{}, 2, 3));
}

TEST(NmpcOptionsTest, BadFieldsAreRefusedByName) {
  const std::vector<std::pair<std::function<void(NmpcOptions&)>, std::string>> cases = {
      {[](NmpcOptions& o) { o.horizon_steps = 0; }, "horizon_steps = 0; must be >= 1"},
      {[](NmpcOptions& o) { o.output_weight = V({1.0}); }, "output_weight size = 1; must be 3"},
      {[](NmpcOptions& o) { o.output_weight = V({1.0, -1.0, 0.0}); }, "output_weight[1] = -1"},
      {[](NmpcOptions& o) { o.input_change_weight = V({1.0, NAN}); },
       "input_change_weight[1] = nan"},
      {[](NmpcOptions& o) { o.terminal_weight = -2.0; }, "terminal_weight = -2"},
      {[](NmpcOptions& o) { o.input_lower = V({0.0, 0.0}); }, "input_upper size = 0"},
      {[](NmpcOptions& o) {
         o.input_lower = V({0.0, 1.0});
         o.input_upper = V({1.0, 1.0});
       },
       "input_lower[1] = 1; must be < input_upper[1] = 1"},
      {[](NmpcOptions& o) {
         o.input_lower = V({0.0});
         o.input_upper = V({1.0});
       },
       "input_lower size = 1; must be 2"},
      {[](NmpcOptions& o) { o.tolerance = 0.0; }, "tolerance = 0"},
      {[](NmpcOptions& o) { o.max_iterations = 0; }, "max_iterations = 0"},
      {[](NmpcOptions& o) { o.time_budget = 0.0; }, "time_budget = 0"},
      {[](NmpcOptions& o) { o.time_budget = NAN; }, "time_budget = nan"},
      {[](NmpcOptions& o) { o.hessian = "newton"; }, "hessian = \"newton\""},
  };
  for (const auto& [change, fragment] : cases) {
    NmpcOptions options;
    change(options);
    test::ExpectInvalidArgument([&] { ValidateNmpcOptions(options, 2, 3); },
                                "Invalid NmpcOptions: " + fragment);
  }
}

}  // namespace
}  // namespace lookahead
