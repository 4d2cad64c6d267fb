// StagedDirectory: a run's outputs appear whole or not at all, stale files go, a live run's
// lock refuses a second one, a dead run's lock is taken over; only an
// earlier output of the same program is replaced, a symbolic link is followed.

#include "lookahead/io/staged_directory.h"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <thread>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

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

// summary.json of a run of `program` that lists `files`.
void WriteOwnSummary(const std::filesystem::path& dir, const std::string& program,
                     const std::vector<std::string>& files) {
  std::ofstream(dir / "summary.json")
      << nlohmann::json{{"tool", "lookahead"}, {"study", program}, {"outputs", {{"files", files}}}}
             .dump();
}

std::string RefusalOf(const std::filesystem::path& target, const std::string& program) {
  try {
    StagedDirectory stage(target, program, "--out");
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(StagedDirectoryTest, CommitReplacesTheTargetWholeAndLeavesNothingBeside) {
  ScratchDirectory dir;
  const auto target = dir.path() / "out";
  std::filesystem::create_directory(target);
  WriteOwnSummary(target, "demo", {"stale.csv", "summary.json"});  // an earlier run's
  std::ofstream(target / "stale.csv") << "old";
  {
    StagedDirectory stage(target, "demo");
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
    StagedDirectory stage(target, "demo");
    std::ofstream(stage.path() / "partial.csv") << "x";
  }
  EXPECT_TRUE(DirectoryEntries(dir.path()).empty()) << "no target, staging or lock";
}

TEST(StagedDirectoryTest, LiveLockRefusesDeadLockIsTakenOver) {
  ScratchDirectory dir;
  const auto target = dir.path() / "out";
  {
    StagedDirectory first(target, "demo");
    try {
      StagedDirectory second(target, "demo");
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
  EXPECT_NO_THROW(StagedDirectory(target, "demo"));
  EXPECT_TRUE(DirectoryEntries(dir.path()).empty());
}

TEST(StagedDirectoryTest, DirectoryOfOtherFilesOrAFileIsRefused) {
  ScratchDirectory dir;
  std::ofstream(dir.path() / "notes.txt") << "mine";
  EXPECT_THROW(StagedDirectory(dir.path(), "demo"), std::invalid_argument);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "notes.txt"));
  EXPECT_THROW(StagedDirectory(dir.path() / "notes.txt", "demo"), std::invalid_argument);
}

// Only a directory that is an earlier output of the same program, holding nothing but the files
// its summary.json lists, is replaced; anything else is refused, naming why, and kept as it is.
TEST(StagedDirectoryTest, ADirectoryThatIsNotThisProgramsOutputIsRefusedAndKept) {
  struct Foreign {
    std::string summary;  // summary.json's text beside important.txt
    std::string why;      // in the message
  };
  const std::string theirs =
      nlohmann::json{{"tool", "lookahead"}, {"study", "other"}, {"outputs", {{"files", {}}}}}.dump();
  const std::string unlisted = nlohmann::json{
      {"tool", "lookahead"}, {"study", "demo"}, {"outputs", {{"files", {"summary.json"}}}}}.dump();
  const std::vector<Foreign> cases = {
      {"{}", "is not one of demo's"},
      {"not json", "is not a JSON object"},
      {theirs, "study = \"other\""},
      {unlisted, "it holds important.txt, which its summary.json does not list"},
  };
  for (const Foreign& foreign : cases) {
    ScratchDirectory dir;
    std::ofstream(dir.path() / "important.txt") << "mine";
    std::ofstream(dir.path() / "summary.json") << foreign.summary;
    const std::string message = RefusalOf(dir.path(), "demo");
    EXPECT_NE(message.find("Invalid output directory: --out = " + dir.path().string()),
              std::string::npos)
        << message;
    EXPECT_NE(message.find(foreign.why), std::string::npos) << message;
    EXPECT_EQ(DirectoryEntries(dir.path()),
              (std::vector<std::string>{"important.txt", "summary.json"}))
        << foreign.summary;
  }
  ScratchDirectory own;
  WriteOwnSummary(own.path(), "demo", {"important.txt", "summary.json"});
  std::ofstream(own.path() / "important.txt") << "an output of demo";
  EXPECT_EQ(RefusalOf(own.path(), "demo"), "") << "every file listed: an earlier output";
}

// A symbolic link as the target is followed: the run's files land in the directory it names,
// the link stays a link. A link to nothing, and an empty path, are refused by name.
TEST(StagedDirectoryTest, ASymbolicLinkIsFollowedAndAnEmptyPathRefused) {
  ScratchDirectory dir;
  std::filesystem::create_directory(dir.path() / "real");
  std::filesystem::create_directory_symlink(dir.path() / "real", dir.path() / "link");
  {
    StagedDirectory stage(dir.path() / "link", "demo");
    std::ofstream(stage.path() / "summary.json") << "new";
    stage.Commit();
  }
  EXPECT_TRUE(std::filesystem::is_symlink(dir.path() / "link"));
  EXPECT_EQ(DirectoryEntries(dir.path() / "real"), std::vector<std::string>{"summary.json"});
  EXPECT_EQ(DirectoryEntries(dir.path()), (std::vector<std::string>{"link", "real"}));

  std::filesystem::create_directory_symlink(dir.path() / "nowhere", dir.path() / "dangling");
  EXPECT_NE(RefusalOf(dir.path() / "dangling", "demo").find("which does not exist"),
            std::string::npos);
  EXPECT_TRUE(std::filesystem::is_symlink(dir.path() / "dangling"));
  EXPECT_NE(RefusalOf("", "demo").find("--out = \"\"; must be a directory path (it is empty)"),
            std::string::npos);
}

// A run killed a moment ago is a zombie until its parent reaps it: its lock is stale.
TEST(StagedDirectoryTest, LockOfAZombieIsTakenOver) {
  ScratchDirectory dir;
  const pid_t zombie = fork();
  if (zombie == 0) _exit(0);
  ASSERT_GT(zombie, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // it has exited, not reaped
  std::ofstream(dir.path() / ".out.lock") << zombie << "\n";
  EXPECT_EQ(RefusalOf(dir.path() / "out", "demo"), "");
  waitpid(zombie, nullptr, 0);
}

TEST(StagedDirectoryTest, RemoveAllStagedDirectoriesCleansUpLiveStages) {
  ScratchDirectory dir;
  StagedDirectory stage(dir.path() / "out", "demo");
  std::ofstream(stage.path() / ".figure.gp.tmp.1.1") << "partial";
  RemoveAllStagedDirectories();
  EXPECT_TRUE(DirectoryEntries(dir.path()).empty());
}

// SIGTERM after RemoveStagedDirectoriesOnInterrupt: the staged files and the lock are removed,
// the message names the program, and the process exits with 128 + 15.
void StageThenInterrupt(const std::filesystem::path& target) {
  StagedDirectory stage(target, "demo");
  std::ofstream(stage.path() / "a.csv") << "partial";
  RemoveStagedDirectoriesOnInterrupt("demo");
  std::raise(SIGTERM);
  for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

TEST(StagedDirectoryDeathTest, AnInterruptRemovesTheStagesAndExits128PlusTheSignal) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  ScratchDirectory dir;
  EXPECT_EXIT(StageThenInterrupt(dir.path() / "out"), ::testing::ExitedWithCode(143),
              "demo: interrupted by SIGTERM; the outputs of this run were removed");
  EXPECT_TRUE(DirectoryEntries(dir.path()).empty()) << "no staging directory or lock left";
}

}  // namespace
}  // namespace lookahead
