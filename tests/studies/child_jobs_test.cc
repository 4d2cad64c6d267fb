// RunChildJobs: a child dies with its runner, even when the runner gets SIGKILL, which no
// handler can forward (run_all's study was left running, reparented, holding its --out lock).

#include "paper/common/child_jobs.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "io/test_directory.h"

namespace lookahead {
namespace {

using ::lookahead::testing::ScratchDirectory;

// The pid the child wrote into `path`, waiting up to 5 s for it; 0 if none came.
pid_t WaitForPidFile(const std::filesystem::path& path) {
  for (int attempt = 0; attempt < 500; ++attempt) {
    std::ifstream file(path);
    std::string line;
    if (std::getline(file, line) && file.good()) return static_cast<pid_t>(std::stol(line));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

// Whether `pid` (our child) ended within `seconds`; its wait status in `status`.
bool EndsWithin(pid_t pid, double seconds, int& status) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(ChildJobsTest, AChildDiesWithItsRunnerEvenOfSigkill) {
  ScratchDirectory dir;
  // Orphans are reparented to this process, so the test can wait for the child.
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  const std::filesystem::path pid_file = dir.path() / "child.pid";
  const ChildJob job{"/bin/sh",
                     {"-c", "echo $$ > '" + pid_file.string() + "'; exec sleep 30"},
                     dir.path() / "child.stdout"};
  const pid_t runner = fork();
  ASSERT_GE(runner, 0);
  if (runner == 0) {
    RunChildJobs({job}, 1, [](std::size_t) {}, [](std::size_t, int, double) {});
    _exit(0);
  }
  const pid_t child = WaitForPidFile(pid_file);
  ASSERT_GT(child, 0) << "the child did not start";
  kill(runner, SIGKILL);
  int status = 0;
  waitpid(runner, &status, 0);
  const bool ended = EndsWithin(child, 2.0, status);
  EXPECT_TRUE(ended) << "the child outlived its runner by 2 s";
  if (ended) {
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  } else {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
  }
  prctl(PR_SET_CHILD_SUBREAPER, 0);
}

}  // namespace
}  // namespace lookahead
