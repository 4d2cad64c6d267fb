#include "lookahead/io/json_summary.h"

#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "io/test_directory.h"
#include "lookahead/version.h"

namespace lookahead {
namespace {

// True when text has pattern's length and, position by position, a decimal digit where pattern
// has 'd' and pattern's character elsewhere (std::regex would cost 4 s of compile time here).
bool MatchesDigitPattern(const std::string& text, const std::string& pattern) {
  if (text.size() != pattern.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool digit = text[i] >= '0' && text[i] <= '9';
    if (pattern[i] == 'd' ? !digit : text[i] != pattern[i]) return false;
  }
  return true;
}

TEST(JsonSummaryTest, RootHasTheContractKeys) {
  JsonSummary summary("figure2", {"figure2", "--quick"});
  const nlohmann::json& root = summary.root();
  EXPECT_EQ(root.at("study"), "figure2");
  EXPECT_EQ(root.at("tool"), "lookahead");
  EXPECT_EQ(root.at("version"), LOOKAHEAD_VERSION);
  EXPECT_EQ(root.at("command_line"), nlohmann::json::array({"figure2", "--quick"}));
  EXPECT_TRUE(root.at("cases").is_array());
  EXPECT_TRUE(root.at("cases").empty());
  const std::string created = root.at("created_utc");
  EXPECT_TRUE(MatchesDigitPattern(created, "dddd-dd-ddTdd:dd:ddZ")) << created;
}

TEST(JsonSummaryTest, CasesAreAppendedInOrderAndMustBeObjects) {
  JsonSummary summary("study");
  summary.AddCase({{"T", 0.1}, {"alpha", 10.0}, {"integrator", "rk4"}});
  summary.AddCase({{"T", 0.2}});
  ASSERT_EQ(summary.cases().size(), 2u);
  EXPECT_EQ(summary.cases()[0].at("integrator"), "rk4");
  EXPECT_EQ(summary.cases()[1].at("T"), 0.2);
  EXPECT_THROW(summary.AddCase(nlohmann::json::array({1, 2})), std::invalid_argument);
  EXPECT_THROW(summary.AddCase(3.0), std::invalid_argument);
  EXPECT_EQ(summary.cases().size(), 2u);
}

TEST(JsonSummaryTest, NonFiniteNumbersAreWrittenAsNull) {
  JsonSummary summary("study");
  summary.AddCase({{"nan", std::numeric_limits<double>::quiet_NaN()},
                   {"inf", std::numeric_limits<double>::infinity()},
                   {"finite", 0.1}});
  const nlohmann::json parsed = nlohmann::json::parse(summary.Dump());
  EXPECT_TRUE(parsed.at("cases")[0].at("nan").is_null());
  EXPECT_TRUE(parsed.at("cases")[0].at("inf").is_null());
  EXPECT_EQ(parsed.at("cases")[0].at("finite").get<double>(), 0.1);
}

TEST(JsonSummaryTest, DoublesRoundTripExactly) {
  JsonSummary summary("study");
  const double values[] = {1.0 / 3.0, 1e-300, std::numeric_limits<double>::denorm_min(),
                           -123456.789012345678};
  for (const double value : values) summary.AddCase({{"value", value}});
  const nlohmann::json parsed = nlohmann::json::parse(summary.Dump());
  for (std::size_t i = 0; i < std::size(values); ++i) {
    EXPECT_EQ(parsed.at("cases")[i].at("value").get<double>(), values[i]);
  }
}

TEST(JsonSummaryTest, DumpUsesTwoSpaceIndentationAndEndsWithNewline) {
  JsonSummary summary("study");
  summary.root()["extra"] = {{"k", 1}};
  const std::string text = summary.Dump();
  EXPECT_NE(text.find("\n  \"cases\": []"), std::string::npos) << text;
  EXPECT_NE(text.find("\n  \"extra\": {\n    \"k\": 1\n  }"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(JsonSummaryTest, WriteIsAtomicAndParsesBack) {
  lookahead::testing::ScratchDirectory dir;
  JsonSummary summary("study", {"study"});
  summary.AddCase({{"T", 0.5}});
  const auto path = dir.path() / "summary.json";
  summary.Write(path);
  std::ifstream in(path);
  const nlohmann::json parsed = nlohmann::json::parse(in);
  EXPECT_EQ(parsed, summary.root());
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"summary.json"});
  EXPECT_THROW(summary.Write(dir.path() / "summary.json" / "x.json"), std::runtime_error);
}

TEST(JsonSummaryTest, VectorsAndMatricesBecomeArrays) {
  Vector v(3);
  v << 1.0, -0.5, std::numeric_limits<double>::quiet_NaN();
  const nlohmann::json array = VectorToJson(v);
  ASSERT_EQ(array.size(), 3u);
  EXPECT_EQ(array[0], 1.0);
  EXPECT_EQ(array[1], -0.5);
  EXPECT_EQ(array.dump(), "[1.0,-0.5,null]");
  Matrix m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(MatrixToJson(m).dump(), "[[1.0,2.0,3.0],[4.0,5.0,6.0]]");
  EXPECT_EQ(VectorToJson(Vector(0)).dump(), "[]");
}

}  // namespace
}  // namespace lookahead
