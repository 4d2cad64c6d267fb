// ListRunOutputs: the files and figures a run wrote, listed in its summary.json.

#include "lookahead/io/output_listing.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "io/test_directory.h"

namespace lookahead {
namespace {

nlohmann::json ReadListedSummary(const std::filesystem::path& dir) {
  nlohmann::json summary;
  std::ifstream(dir / "summary.json") >> summary;
  return summary;
}

TEST(OutputListingTest, RunOutputsListEveryFileAndEachPngWithItsSvg) {
  testing::ScratchDirectory dir;
  std::filesystem::create_directories(dir.path() / "sub");
  std::ofstream(dir.path() / "a.png") << "png";
  std::ofstream(dir.path() / "a.svg") << "svg";
  std::ofstream(dir.path() / "sub" / "b.png") << "png";  // no SVG beside it
  std::ofstream(dir.path() / "c.csv") << "t\n";
  std::ofstream(dir.path() / "summary.json") << R"({"tool": "lookahead", "outputs": {"csv": ["c.csv"]}})";
  ListRunOutputs(dir.path());
  const nlohmann::json outputs = ReadListedSummary(dir.path()).at("outputs");
  EXPECT_EQ(outputs.at("files"), (std::vector<std::string>{"a.png", "a.svg", "c.csv", "sub/b.png",
                                                           "summary.json"}));
  EXPECT_EQ(outputs.at("csv"), std::vector<std::string>{"c.csv"}) << "the run's own keys kept";
  EXPECT_EQ(outputs.at("figures"),
            nlohmann::json::parse(R"([{"png": "a.png", "svg": "a.svg"}, {"png": "sub/b.png"}])"));
  // Figures the run listed itself are kept as it gave them.
  std::ofstream(dir.path() / "summary.json") << R"({"outputs": {"figures": ["mine"]}})";
  ListRunOutputs(dir.path());
  EXPECT_EQ(ReadListedSummary(dir.path()).at("outputs").at("figures"),
            std::vector<std::string>{"mine"});
  // No summary.json: nothing is written.
  testing::ScratchDirectory empty;
  ListRunOutputs(empty.path());
  EXPECT_FALSE(std::filesystem::exists(empty.path() / "summary.json"));
}

}  // namespace
}  // namespace lookahead
