#include "lookahead/io/staged_directory.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "lookahead/io/output_listing.h"

namespace lookahead {
namespace {

std::mutex& RegistryMutex() {
  static std::mutex mutex;
  return mutex;
}

std::vector<StagedDirectory*>& Registry() {
  static std::vector<StagedDirectory*> registry;
  return registry;
}

[[noreturn]] void ThrowInvalidTarget(const std::string& argument,
                                     const std::filesystem::path& target, const std::string& why) {
  throw std::invalid_argument("Invalid output directory: " + argument + " = " + target.string() +
                              "; must be " + why);
}

std::filesystem::path Beside(const std::filesystem::path& target, const std::string& suffix) {
  return target.parent_path() / ("." + target.filename().string() + suffix);
}

// The target made absolute and without a trailing separator, so that its file name is its
// last component ("out/" -> ".../out"); a symbolic link is followed to the directory it names,
// so that the run replaces that directory, never the link.
std::filesystem::path Normalised(const std::filesystem::path& target, const std::string& argument) {
  if (target.empty()) ThrowInvalidTarget(argument, "\"\"", "a directory path (it is empty)");
  std::filesystem::path path = std::filesystem::absolute(target).lexically_normal();
  if (path.filename().empty()) path = path.parent_path();
  std::error_code error;
  if (!std::filesystem::is_symlink(std::filesystem::symlink_status(path, error))) return path;
  const std::filesystem::path resolved = std::filesystem::canonical(path, error);
  if (error) {
    ThrowInvalidTarget(argument, path, "a directory or a symbolic link to one (it is a link to " +
                                           std::filesystem::read_symlink(path, error).string() +
                                           ", which does not exist)");
  }
  return resolved;
}

void CheckTarget(const std::string& argument, const std::filesystem::path& target,
                 const std::string& program) {
  std::error_code error;
  const auto status = std::filesystem::status(target, error);
  if (!std::filesystem::exists(status)) return;
  if (!std::filesystem::is_directory(status)) {
    ThrowInvalidTarget(argument, target, "a directory (it is a file)");
  }
  const std::string why = WhyNotReplaceableOutput(target, program);
  if (why.empty()) return;
  ThrowInvalidTarget(argument, target,
                     "new, empty or the output of an earlier run of " + program + " (" + why +
                         "; the run replaces the whole directory, so it is left as it is)");
}

// The pid in a lock file, or 0.
pid_t LockOwner(const std::filesystem::path& lock) {
  std::ifstream file(lock);
  long pid = 0;
  file >> pid;
  return file ? static_cast<pid_t>(pid) : 0;
}

// True while `pid` runs: it exists and is not a zombie (state Z in /proc/<pid>/stat on
// Linux), since a run killed a moment ago stays a zombie until its parent reaps it.
bool IsRunning(pid_t pid) {
  if (pid <= 0 || (kill(pid, 0) != 0 && errno != EPERM)) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const std::size_t name_end = line.rfind(')');  // "pid (name) state ..."
  return name_end == std::string::npos || name_end + 2 >= line.size() || line[name_end + 2] != 'Z';
}

// Whether the lock's owner still runs after a short wait: a run being killed (its driver got
// SIGKILL, so it did too) releases the lock a moment later; a live run keeps it.
bool StillRunningAfterAWhile(pid_t owner) {
  constexpr auto kWait = std::chrono::seconds(1);
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while (IsRunning(owner)) {
    if (owner == getpid() || std::chrono::steady_clock::now() >= deadline) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Creates the lock holding our pid; a lock of a process that is gone is taken over.
void TakeLock(const std::string& argument, const std::filesystem::path& lock,
              const std::filesystem::path& target) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = open(lock.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const std::string pid = std::to_string(getpid()) + "\n";
      const bool written = write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
      close(fd);
      if (written) return;
      std::filesystem::remove(lock);
      ThrowInvalidTarget(argument, target,
                         "in a writable directory (cannot write " + lock.string() + ")");
    }
    if (errno != EEXIST) {
      ThrowInvalidTarget(argument, target, "in a writable directory (cannot create " +
                                               lock.string() + ": " + std::strerror(errno) + ")");
    }
    const pid_t owner = LockOwner(lock);
    if (StillRunningAfterAWhile(owner)) {
      ThrowInvalidTarget(argument, target,
                         "free: another run (pid " + std::to_string(owner) +
                             ") is writing it and holds the lock " + lock.string() +
                             "; wait for it to finish or choose another " + argument);
    }
    // Stale: its run was killed (SIGKILL), so its staging directory is garbage too.
    std::error_code ignored;
    if (owner > 0) {
      std::filesystem::remove_all(Beside(target, ".staging." + std::to_string(owner)), ignored);
    }
    std::filesystem::remove(lock, ignored);
  }
  ThrowInvalidTarget(argument, target, "free (cannot take the lock " + lock.string() + ")");
}

// Exchanges two existing directories atomically; false when the system cannot.
bool ExchangeDirectories(const std::filesystem::path& a, const std::filesystem::path& b) {
#ifdef RENAME_EXCHANGE
  return renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
#else
  (void)a;
  (void)b;
  return false;
#endif
}

void Rename(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code error;
  std::filesystem::rename(from, to, error);
  if (error) {
    throw std::runtime_error("Cannot move " + from.string() + " to " + to.string() + ": " +
                             error.message());
  }
}

}  // namespace

StagedDirectory::StagedDirectory(std::filesystem::path target, std::string program,
                                 std::string argument)
    : target_(Normalised(target, argument)),
      lock_(Beside(target_, ".lock")),
      staging_(Beside(target_, ".staging." + std::to_string(getpid()))) {
  std::error_code error;
  std::filesystem::create_directories(target_.parent_path(), error);
  if (error || !std::filesystem::is_directory(target_.parent_path())) {
    ThrowInvalidTarget(argument, target_, "in a directory that can be created (" +
                                              target_.parent_path().string() + ": " +
                                              (error ? error.message() : "not a directory") + ")");
  }
  CheckTarget(argument, target_, program);
  TakeLock(argument, lock_, target_);
  std::filesystem::remove_all(staging_, error);
  if (!std::filesystem::create_directory(staging_, error) || error) {
    std::filesystem::remove(lock_, error);
    ThrowInvalidTarget(argument, target_,
                       "in a writable directory (cannot create " + staging_.string() + ")");
  }
  std::lock_guard<std::mutex> guard(RegistryMutex());
  Registry().push_back(this);
}

StagedDirectory::~StagedDirectory() {
  {
    std::lock_guard<std::mutex> guard(RegistryMutex());
    auto& registry = Registry();
    registry.erase(std::remove(registry.begin(), registry.end(), this), registry.end());
  }
  std::error_code ignored;
  if (!committed_) std::filesystem::remove_all(staging_, ignored);
  std::filesystem::remove(lock_, ignored);
}

void StagedDirectory::Commit() {
  if (committed_) throw std::logic_error("StagedDirectory::Commit called twice");
  std::error_code error;
  if (!std::filesystem::exists(target_, error)) {
    Rename(staging_, target_);
  } else if (ExchangeDirectories(staging_, target_)) {
    std::filesystem::remove_all(staging_, error);  // now the previous target
  } else {
    const std::filesystem::path old = Beside(target_, ".old." + std::to_string(getpid()));
    std::filesystem::remove_all(old, error);
    Rename(target_, old);
    Rename(staging_, target_);
    std::filesystem::remove_all(old, error);
  }
  committed_ = true;
  staging_ = target_;
  std::filesystem::remove(lock_, error);
}

void RemoveAllStagedDirectories() noexcept {
  std::lock_guard<std::mutex> guard(RegistryMutex());
  for (StagedDirectory* stage : Registry()) {
    std::error_code ignored;
    if (stage->path() == stage->target()) continue;  // committed: the lock is gone already
    {
      // Files may still be appearing in it (the run is being stopped): try a few times.
      for (int attempt = 0; attempt < 3 && std::filesystem::exists(stage->path(), ignored);
           ++attempt) {
        std::filesystem::remove_all(stage->path(), ignored);
      }
    }
    std::filesystem::remove(Beside(stage->target(), ".lock"), ignored);
  }
}

namespace {

int g_signal_pipe[2] = {-1, -1};

void OnInterruptSignal(int signal_number) {
  const auto byte = static_cast<unsigned char>(signal_number);
  const int saved = errno;
  (void)!write(g_signal_pipe[1], &byte, 1);  // async-signal-safe; the thread does the rest
  errno = saved;
}

}  // namespace

// A thread waits for the signal handler's byte, removes every staged directory and its lock,
// and exits with 130 (SIGINT) or 143 (SIGTERM).
void RemoveStagedDirectoriesOnInterrupt(const std::string& program) {
  static std::once_flag once;
  std::call_once(once, [&program] {
    if (pipe2(g_signal_pipe, O_CLOEXEC) != 0) return;
    std::thread([name = program] {
      unsigned char byte = 0;
      while (read(g_signal_pipe[0], &byte, 1) != 1) {
        if (errno != EINTR) return;
      }
      RemoveAllStagedDirectories();
      const std::string message = name + ": interrupted by " +
                                  (byte == SIGINT ? "SIGINT" : "SIGTERM") +
                                  "; the outputs of this run were removed\n";
      (void)!write(STDERR_FILENO, message.data(), message.size());
      _exit(128 + byte);
    }).detach();
    struct sigaction action = {};
    action.sa_handler = OnInterruptSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
  });
}

}  // namespace lookahead
