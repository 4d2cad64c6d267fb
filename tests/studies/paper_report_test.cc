#include "paper/common/paper_report.h"

#include <string>

#include <gtest/gtest.h>

namespace lookahead {
namespace {

PaperValue Value(std::string quantity, std::string paper) {
  return {"pendulum_sine", "T = 0.2, alpha = 8", std::move(quantity), std::move(paper), "Fig. 5",
          ""};
}

TEST(PaperReportTest, ParseCsvHandlesQuotesCommasLineBreaksAndCrLf) {
  const auto rows = ParseCsv("a,b,c\r\n\"x, y\",\"say \"\"hi\"\"\",\"two\nlines\"\n\n1,,3");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"x, y", "say \"hi\"", "two\nlines"}));
  EXPECT_EQ(rows[2], (std::vector<std::string>{"1", "", "3"}));
  EXPECT_THROW(ParseCsv("a,\"open"), std::invalid_argument);
}

TEST(PaperReportTest, FindDottedWalksObjectsAndArrays) {
  const nlohmann::json c = {{"metrics", {{"final_output", {0.5, 2.0}}, {"E", 1.5}}}};
  ASSERT_NE(FindDotted(c, "metrics.final_output.1"), nullptr);
  EXPECT_EQ(*FindDotted(c, "metrics.final_output.1"), 2.0);
  EXPECT_EQ(FindDotted(c, "metrics.final_output.2"), nullptr);
  EXPECT_EQ(FindDotted(c, "metrics.missing"), nullptr);
  const nlohmann::json summary = {{"cases", {{{"label", "A"}, {"x", 1}}, {{"label", "B"}}}}};
  ASSERT_NE(FindCase(summary, "A"), nullptr);
  EXPECT_EQ((*FindCase(summary, "A"))["x"], 1);
  EXPECT_EQ(FindCase(summary, "C"), nullptr);
  EXPECT_EQ(FindCase(summary, ""), &summary);
}

TEST(PaperReportTest, CompareWithPaperGeneratesTheDifferenceFromOurValue) {
  const nlohmann::json ours = 1.5;
  // (1.5 - 1.2) / 1.2 = +25%.
  EXPECT_EQ(CompareWithPaper(Value("metrics.E", "1.2"), &ours),
            "ours 1.5; difference (ours - paper) / |paper| = +25%");
  const nlohmann::json zero_ours = 0.25;
  EXPECT_EQ(CompareWithPaper(Value("metrics.E", "0"), &zero_ours),
            "ours 0.25; difference ours - paper = 0.25");
  EXPECT_EQ(CompareWithPaper(Value("metrics.E", "> 1"), &ours), "ours 1.5: holds");
  EXPECT_EQ(CompareWithPaper(Value("metrics.E", "< 1"), &ours), "ours 1.5: does not hold");
  const nlohmann::json yes = true;
  EXPECT_EQ(CompareWithPaper(Value("metrics.diverged", "true"), &yes), "ours true: agrees");
  EXPECT_EQ(CompareWithPaper(Value("metrics.diverged", "false"), &yes), "ours true: disagrees");
  EXPECT_EQ(CompareWithPaper(Value("metrics.E", "tracks"), &ours),
            "ours 1.5 (qualitative statement)");
  const nlohmann::json null_value;
  EXPECT_EQ(CompareWithPaper(Value("metrics.E", "1"), &null_value),
            "ours null (not finite or not computed)");
  EXPECT_EQ(CompareWithPaper(Value("metrics.E", "1"), nullptr), "not in our summary");
  EXPECT_EQ(CompareWithPaper(Value("", "8 robots"), nullptr),
            "not compared (no quantity of ours for this)");
}

TEST(PaperReportTest, ReportHasFiguresTablesAndMarksMissingStudies) {
  StudyRecord done;
  done.name = "pendulum_sine";
  done.status = StudyRecord::Status::kDone;
  done.directory = "pendulum_sine";
  done.figures = {"pendulum_sine/pendulum_sine.png"};
  done.summary = nlohmann::json{
      {"cases",
       {{{"label", "T = 0.2, alpha = 8"},
         {"metrics", {{"error_integral", 1.5}, {"diverged", false}}}}}}};
  StudyRecord missing;
  missing.name = "platoon";
  missing.status = StudyRecord::Status::kMissing;
  const std::vector<PaperValue> values{Value("metrics.error_integral", "1.419"),
                                       {"platoon", "", "", "8", "Sec. III.C", "robots"}};
  const std::string report = BuildReport({done, missing}, values, {"1.0", "now", "run_all", false});
  EXPECT_NE(report.find("![pendulum_sine: pendulum_sine](pendulum_sine/pendulum_sine.png)"),
            std::string::npos);
  EXPECT_NE(report.find("| T = 0.2, alpha = 8 | `metrics.error_integral` | 1.419 | Fig. 5 | ours 1.5;"),
            std::string::npos);
  EXPECT_NE(report.find("MISSING"), std::string::npos);
  EXPECT_NE(report.find("no run (MISSING"), std::string::npos);
}

// A paper row whose case or quantity is not in the summary of a study that
// ran compares nothing (REPORT.md said "case not in our summary" for 9 rows); run_all fails
// on such rows, listed here. Rows of studies that did not run are not counted.
TEST(PaperReportTest, UnmatchedPaperRowsAreListed) {
  StudyRecord done;
  done.name = "pendulum_sine";
  done.status = StudyRecord::Status::kDone;
  done.summary = nlohmann::json{
      {"explanation", {{"T_star", 0.52}}},
      {"cases", {{{"label", "T = 0.2, alpha = 8"}, {"metrics", {{"error_integral", 1.5}}}}}}};
  StudyRecord missing;
  missing.name = "platoon";
  missing.status = StudyRecord::Status::kMissing;
  const std::vector<PaperValue> values{
      Value("metrics.error_integral", "1.419"),
      Value("metrics.no_such_key", "1"),
      {"pendulum_sine", "T = 9", "metrics.error_integral", "1", "Fig. 5", ""},
      {"pendulum_sine", "", "explanation.T_star", "0.53", "Sec. III.A", ""},
      {"pendulum_sine", "T = 0.2, alpha = 8", "", "tracks", "Fig. 5", ""},
      {"platoon", "nothing", "metrics.x", "8", "Sec. III.C", ""}};
  const std::vector<std::string> unmatched = UnmatchedPaperRows({done, missing}, values);
  ASSERT_EQ(unmatched.size(), 2u);
  EXPECT_EQ(unmatched[0], "pendulum_sine: case \"T = 0.2, alpha = 8\" has no metrics.no_such_key");
  EXPECT_EQ(unmatched[1], "pendulum_sine: case \"T = 9\" not in the summary");
}

}  // namespace
}  // namespace lookahead
