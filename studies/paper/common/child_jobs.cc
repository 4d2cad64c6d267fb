#include "paper/common/child_jobs.h"

#include <fcntl.h>
#include <signal.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <map>

extern char** environ;

namespace lookahead {
namespace {

// Running children, read by the signal handler: a fixed array of sig_atomic_t slots (0: free).
constexpr std::size_t kMaxChildren = 64;
std::array<volatile sig_atomic_t, kMaxChildren> g_children{};
volatile sig_atomic_t g_signal = 0;

void ForwardSignal(int signal_number) {
  g_signal = signal_number;
  for (const volatile sig_atomic_t& child : g_children) {
    if (child > 0) kill(static_cast<pid_t>(child), signal_number);
  }
}

// In the child between fork and exec (async-signal-safe calls only): dies with its parent,
// since the kernel sends SIGKILL to it when the parent dies (a SIGKILL to run_all, which no
// handler sees, would otherwise leave the study running, holding its --out lock); the parent
// may have died before prctl, hence the getppid check. Then stdout to the file, and exec.
[[noreturn]] void ExecChild(pid_t parent, const char* stdout_path, char* const* argv) {
#ifdef __linux__
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
#endif
  const int fd = open(stdout_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0) _exit(127);
  execve(argv[0], argv, environ);
  _exit(127);
}

// Starts the job; its pid, or -1 when it could not be started (the program not executable).
pid_t Spawn(const ChildJob& job) {
  std::vector<std::string> storage{job.program.string()};
  storage.insert(storage.end(), job.args.begin(), job.args.end());
  std::vector<char*> argv;
  for (std::string& arg : storage) argv.push_back(arg.data());
  argv.push_back(nullptr);
  if (access(argv[0], X_OK) != 0) return -1;
  const std::string stdout_path = job.stdout_path.string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) ExecChild(parent, stdout_path.c_str(), argv.data());
  return pid;
}

void Track(pid_t pid, bool running) {
  for (volatile sig_atomic_t& slot : g_children) {
    if (running ? slot == 0 : slot == pid) {
      slot = running ? pid : 0;
      return;
    }
  }
}

int ExitStatus(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

void InstallChildSignalForwarding() {
  struct sigaction action = {};
  action.sa_handler = ForwardSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: waitpid returns EINTR and loops
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int ReceivedChildSignal() { return g_signal; }

void RunChildJobs(const std::vector<ChildJob>& jobs, int max_parallel,
                  const std::function<void(std::size_t)>& on_start,
                  const std::function<void(std::size_t, int, double)>& on_finish) {
  using Clock = std::chrono::steady_clock;
  const std::size_t limit =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(max_parallel, 1)), 1, kMaxChildren);
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    while (!g_signal && next < jobs.size() && running.size() < limit) {
      on_start(next);
      const pid_t pid = Spawn(jobs[next]);
      if (pid < 0) {
        on_finish(next++, -1, 0.0);
        continue;
      }
      Track(pid, true);
      if (g_signal) kill(pid, g_signal);  // arrived between the spawn and Track
      running.emplace(pid, std::make_pair(next++, Clock::now()));
    }
    if (running.empty()) break;  // a signal stopped the start of the rest
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;  // no child left to wait for (cannot happen while `running` is not empty)
    }
    const auto found = running.find(pid);
    if (found == running.end()) continue;
    Track(pid, false);
    const auto [index, start] = found->second;
    running.erase(found);
    on_finish(index, ExitStatus(status),
              std::chrono::duration<double>(Clock::now() - start).count());
  }
}

}  // namespace lookahead
