#pragma once
/// @file
/// Runs programs as child processes, a few at once, each with its stdout in a file; SIGINT and
/// SIGTERM to this process are forwarded to every running child, which is then waited for.
/// A child dies with this process (on Linux the kernel sends it SIGKILL when its parent dies,
/// PR_SET_PDEATHSIG), so a SIGKILL to the runner, which no handler sees, leaves no study
/// running on, holding its output directory's lock.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace lookahead {

/// One program to run: `program args...`, its stdout written to `stdout_path`.
struct ChildJob {
  std::filesystem::path program;
  std::vector<std::string> args;
  std::filesystem::path stdout_path;
};

/// Installs the SIGINT / SIGTERM handlers that forward the signal to every running child.
void InstallChildSignalForwarding();

/// The signal received since InstallChildSignalForwarding (SIGINT or SIGTERM), else 0.
int ReceivedChildSignal();

/// Runs `jobs` in order, at most `max_parallel` at a time. `on_start(i)` is called just before
/// job i starts, `on_finish(i, exit_status, seconds)` when it ended: exit_status is the exit
/// code, 128 + signal when it was killed, -1 when it could not be started. After a signal no
/// job is started; the running ones get the signal and are waited for. Call it from a thread
/// that outlives the jobs (the main thread): the kernel ties the children's death signal to the
/// thread that started them.
void RunChildJobs(const std::vector<ChildJob>& jobs, int max_parallel,
                  const std::function<void(std::size_t)>& on_start,
                  const std::function<void(std::size_t, int, double)>& on_finish);

}  // namespace lookahead
