#include "lookahead/io/staged_directory.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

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

[[noreturn]] void ThrowInvalidTarget(const std::filesystem::path& target, const std::string& why) {
  throw std::invalid_argument("Invalid output directory: out = " + target.string() +
                              "; must be " + why);
}

std::filesystem::path Beside(const std::filesystem::path& target, const std::string& suffix) {
  return target.parent_path() / ("." + target.filename().string() + suffix);
}

// The target made absolute and without a trailing separator, so that its file name is its
// last component ("out/" -> ".../out").
std::filesystem::path Normalised(const std::filesystem::path& target) {
  std::filesystem::path path = std::filesystem::absolute(target).lexically_normal();
  if (path.filename().empty()) path = path.parent_path();
  return path;
}

void CheckTarget(const std::filesystem::path& target, const std::string& marker) {
  std::error_code error;
  const auto status = std::filesystem::status(target, error);
  if (!std::filesystem::exists(status)) return;
  if (!std::filesystem::is_directory(status)) {
    ThrowInvalidTarget(target, "a directory (it is a file)");
  }
  if (std::filesystem::is_empty(target, error) || std::filesystem::exists(target / marker)) return;
  ThrowInvalidTarget(target, "new, empty or the output of an earlier run (it holds other files "
                             "but no " + marker + "; the run replaces the whole directory)");
}

// The pid in a lock file, or 0.
pid_t LockOwner(const std::filesystem::path& lock) {
  std::ifstream file(lock);
  long pid = 0;
  file >> pid;
  return file ? static_cast<pid_t>(pid) : 0;
}

bool IsRunning(pid_t pid) { return pid > 0 && (kill(pid, 0) == 0 || errno == EPERM); }

// Creates the lock holding our pid; a lock of a process that is gone is taken over.
void TakeLock(const std::filesystem::path& lock, const std::filesystem::path& target) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = open(lock.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const std::string pid = std::to_string(getpid()) + "\n";
      const bool written = write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
      close(fd);
      if (written) return;
      std::filesystem::remove(lock);
      ThrowInvalidTarget(target, "in a writable directory (cannot write " + lock.string() + ")");
    }
    if (errno != EEXIST) {
      ThrowInvalidTarget(target, "in a writable directory (cannot create " + lock.string() +
                                     ": " + std::strerror(errno) + ")");
    }
    const pid_t owner = LockOwner(lock);
    if (IsRunning(owner)) {
      ThrowInvalidTarget(target, "free: another run (pid " + std::to_string(owner) +
                                     ") is writing it; wait for it or choose another --out");
    }
    // Stale: its run was killed (SIGKILL), so its staging directory is garbage too.
    std::error_code ignored;
    if (owner > 0) {
      std::filesystem::remove_all(Beside(target, ".staging." + std::to_string(owner)), ignored);
    }
    std::filesystem::remove(lock, ignored);
  }
  ThrowInvalidTarget(target, "free (cannot take the lock " + lock.string() + ")");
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

StagedDirectory::StagedDirectory(std::filesystem::path target, std::string marker)
    : target_(Normalised(target)),
      lock_(Beside(target_, ".lock")),
      staging_(Beside(target_, ".staging." + std::to_string(getpid()))) {
  std::error_code error;
  std::filesystem::create_directories(target_.parent_path(), error);
  if (error || !std::filesystem::is_directory(target_.parent_path())) {
    ThrowInvalidTarget(target_, "in a directory that can be created (" +
                                    target_.parent_path().string() + ": " +
                                    (error ? error.message() : "not a directory") + ")");
  }
  CheckTarget(target_, marker);
  TakeLock(lock_, target_);
  std::filesystem::remove_all(staging_, error);
  if (!std::filesystem::create_directory(staging_, error) || error) {
    std::filesystem::remove(lock_, error);
    ThrowInvalidTarget(target_, "in a writable directory (cannot create " + staging_.string() + ")");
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

}  // namespace lookahead
