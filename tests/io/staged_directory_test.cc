// StagedDirectory: a run's outputs appear whole or not at all, stale files go, a live run's
// lock refuses a second one, a dead run's lock is taken over.

#include "lookahead/io/staged_directory.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/test_directory.h"

namespace lookahead {
namespace {

using ::lookahead::testing::ScratchDirectory;

std::vector<std::string> DirectoryEntries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(StagedDirectoryTest, CommitReplacesTheTargetWholeAndLeavesNothingBeside) {
  ScratchDirectory dir;
  const auto target = dir.path() / "out";
  std::filesystem::create_directory(target);
  std::ofstream(target / "summary.json") << "old";
  std::ofstream(target / "stale.csv") << "old";
  {
    StagedDirectory stage(target, "summary.json");
    EXPECT_NE(stage.path(), target);
    EXPECT_EQ(stage.path().parent_path(), target.parent_path());
    std::ofstream(stage.path() / "summary.json") << "new";
    EXPECT_EQ(DirectoryEntries(target), (std::vector<std::string>{"stale.csv", "summary.json"}))
        << "the target is untouched until Commit";
    stage.Commit();
    EXPECT_EQ(stage.path(), target);
  }
  EXPECT_EQ(DirectoryEntries(target), std::vector<std::string>{"summary.json"});
  EXPECT_EQ(DirectoryEntries(dir.path()), std::vector<std::string>{"out"});
}

TEST(StagedDirectoryTest, WithoutCommitTheTargetStaysAndTheStagingGoes) {
  ScratchDirectory dir;
  const auto target = dir.path() / "new";
  {
    StagedDirectory stage(target, "summary.json");
    std::ofstream(stage.path() / "partial.csv") << "x";
  }
  EXPECT_TRUE(DirectoryEntries(dir.path()).empty()) << "no target, staging or lock";
}

TEST(StagedDirectoryTest, LiveLockRefusesDeadLockIsTakenOver) {
  ScratchDirectory dir;
  const auto target = dir.path() / "out";
  {
    StagedDirectory first(target, "summary.json");
    try {
      StagedDirectory second(target, "summary.json");
      ADD_FAILURE() << "no throw";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("another run (pid " + std::to_string(getpid())),
                std::string::npos)
          << error.what();
    }
  }
  // A lock left by a run killed with SIGKILL: a pid that is not running.
  std::ofstream(dir.path() / ".out.lock") << "2147483646\n";
  std::filesystem::create_directory(dir.path() / ".out.staging.2147483646");
  EXPECT_NO_THROW(StagedDirectory(target, "summary.json"));
  EXPECT_TRUE(DirectoryEntries(dir.path()).empty());
}

TEST(StagedDirectoryTest, DirectoryOfOtherFilesOrAFileIsRefused) {
  ScratchDirectory dir;
  std::ofstream(dir.path() / "notes.txt") << "mine";
  EXPECT_THROW(StagedDirectory(dir.path(), "summary.json"), std::invalid_argument);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "notes.txt"));
  EXPECT_THROW(StagedDirectory(dir.path() / "notes.txt", "summary.json"), std::invalid_argument);
}

TEST(StagedDirectoryTest, RemoveAllStagedDirectoriesCleansUpLiveStages) {
  ScratchDirectory dir;
  StagedDirectory stage(dir.path() / "out", "summary.json");
  std::ofstream(stage.path() / ".figure.gp.tmp.1.1") << "partial";
  RemoveAllStagedDirectories();
  EXPECT_TRUE(DirectoryEntries(dir.path()).empty());
}

}  // namespace
}  // namespace lookahead
