// Sweep grids: the value syntax, product and zip order, and bad specs refused naming the field.

#include "lookahead/sweep/sweep_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace lookahead {
namespace {

std::string ErrorOf(const std::string& spec) {
  try {
    ParseSweepAxis(spec);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(accepted)";
}

std::vector<std::string> Texts(const SweepAxis& axis) {
  std::vector<std::string> texts;
  for (const SweepValue& value : axis.values) texts.push_back(value.text);
  return texts;
}

TEST(SweepGridTest, ListsOfNumbersAndNames) {
  const SweepAxis numbers = ParseSweepAxis("controller.T=0.1,0.25,2");
  EXPECT_EQ(numbers.field, "controller.T");
  EXPECT_EQ(Texts(numbers), (std::vector<std::string>{"0.1", "0.25", "2"}));
  EXPECT_EQ(*numbers.values[1].number, 0.25);
  const SweepAxis names = ParseSweepAxis("lookahead.integrator=euler,rk4,cvodes-bdf");
  EXPECT_EQ(Texts(names), (std::vector<std::string>{"euler", "rk4", "cvodes-bdf"}));
  EXPECT_FALSE(names.values[0].is_number());
  EXPECT_EQ(ParseSweepAxis("simulation.x0[1]=-0.5").values[0].number, -0.5);
}

TEST(SweepGridTest, RangesIncludeTheirEndsExactly) {
  const SweepAxis lin = ParseSweepAxis("controller.alpha=lin:1:2:5");
  EXPECT_EQ(Texts(lin), (std::vector<std::string>{"1", "1.25", "1.5", "1.75", "2"}));
  const SweepAxis log = ParseSweepAxis("lookahead.rtol=log:1e-8:1e-4:5");
  ASSERT_EQ(log.values.size(), 5u);
  EXPECT_EQ(*log.values.front().number, 1e-8);
  EXPECT_EQ(*log.values.back().number, 1e-4);
  EXPECT_NEAR(*log.values[2].number, 1e-6, 1e-6 * 1e-14);  // exp/log of |ln| ~ 14: ~50 eps
  const SweepAxis seq = ParseSweepAxis("noise.seed=seq:3:9:3");
  EXPECT_EQ(Texts(seq), (std::vector<std::string>{"3", "6", "9"}));
  EXPECT_EQ(ParseSweepAxis("a=lin:0.5:0.5:1").values.size(), 1u);
}

// Every value's text reads back as the number (what makes a CSV identical after a restart).
TEST(SweepGridTest, NumberTextsReadBackExactly) {
  for (const SweepValue& value : ParseSweepAxis("x=log:1e-3:7:41").values) {
    EXPECT_EQ(std::stod(value.text), *value.number);
  }
  EXPECT_EQ(FormatSweepNumber(0.1), "0.1");
  EXPECT_EQ(FormatSweepNumber(std::nan("")), "nan");
  EXPECT_EQ(FormatSweepNumber(-INFINITY), "-inf");
}

TEST(SweepGridTest, BadSpecsAreRefusedNamingTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"controller.T=lin:1:2", "controller.T"},
      {"controller.T=lin:1:2:0", "controller.T"},
      {"controller.T=log:0:1:4", "controller.T"},
      {"controller.T=lin:1:x:3", "controller.T"},
      {"controller.T=0x10", "controller.T"},
      {"controller.T=1,,2", "controller.T"},
      {"controller.T=nan", "controller.T"},
      {"controller.T=", "controller.T"},
      {"controller.T=geo:1:2:3", "controller.T"},
      {"noise.seed=seq:5:1", "noise.seed"},
      {"noise.seed=seq:1:5:0", "noise.seed"},
      {"1bad=1", "1bad"},
      {"simulation.x0[=1", "simulation.x0["},
  };
  for (const auto& [spec, field] : cases) {
    const std::string message = ErrorOf(spec);
    EXPECT_NE(message.find(field), std::string::npos) << spec << " -> " << message;
    EXPECT_NE(message.find("Invalid grid"), std::string::npos) << spec << " -> " << message;
  }
  EXPECT_NE(ErrorOf("no_equals_sign").find("FIELD=VALUES"), std::string::npos);
}

// Product: the first axis slowest. Zip: element by element.
TEST(SweepGridTest, ProductAndZipOrder) {
  const SweepGrid product({ParseSweepAxis("a=1,2"), ParseSweepAxis("b=x,y,z")},
                          SweepCombination::kProduct);
  ASSERT_EQ(product.size(), 6u);
  EXPECT_EQ(product.dimension(), 2u);
  const SweepPoint p = product.Point(4);
  EXPECT_EQ(p.index, 4u);
  EXPECT_EQ(p.Find("a")->text, "2");
  EXPECT_EQ(p.Find("b")->text, "y");
  EXPECT_EQ(p.Find("c"), nullptr);
  EXPECT_THROW(product.Point(6), std::out_of_range);
  EXPECT_EQ(product.Describe(), "product a=1,2 x b=x,y,z");

  const SweepGrid zip({ParseSweepAxis("a=1,2,3"), ParseSweepAxis("b=x,y,z")},
                      SweepCombination::kZip);
  ASSERT_EQ(zip.size(), 3u);
  EXPECT_EQ(zip.dimension(), 1u);
  EXPECT_EQ(zip.Point(2).Find("a")->text, "3");
  EXPECT_EQ(zip.Point(2).Find("b")->text, "z");
}

TEST(SweepGridTest, BadGridsAreRefusedNamingTheField) {
  try {
    SweepGrid({ParseSweepAxis("a=1,2"), ParseSweepAxis("b=1,2,3")}, SweepCombination::kZip);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("b"), std::string::npos);
  }
  EXPECT_THROW(SweepGrid({ParseSweepAxis("a=1"), ParseSweepAxis("a=2")},
                         SweepCombination::kProduct),
               std::invalid_argument);
  EXPECT_THROW(SweepGrid({}, SweepCombination::kProduct), std::invalid_argument);
  EXPECT_THROW(SweepGrid({ParseSweepAxis("a=seq:1:100000"), ParseSweepAxis("b=seq:1:100000")},
                         SweepCombination::kProduct),
               std::invalid_argument);
  // One point beyond kMaxSweepPoints (10^8 points were accepted and held 10 GB before the
  // first ran).
  EXPECT_THROW(SweepGrid({ParseSweepAxis("a=seq:1:10000"), ParseSweepAxis("b=seq:1:10000")},
                         SweepCombination::kProduct),
               std::invalid_argument);
  const std::string last = std::to_string(kMaxSweepPoints / 1000 + 1);
  try {
    SweepGrid({ParseSweepAxis("a=seq:1:1000"), ParseSweepAxis("b=seq:1:" + last)},
              SweepCombination::kProduct);
    ADD_FAILURE() << "a grid beyond kMaxSweepPoints was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(std::to_string(kMaxSweepPoints) + " points"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace lookahead
