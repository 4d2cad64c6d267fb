#pragma once
/// @file
/// A run's output directory that appears whole or not at all: the run writes into a hidden
/// staging directory beside the target, and Commit() swaps it into place, so a reader never
/// sees one run's CSV beside another run's summary, files of an earlier run never stay beside
/// the new ones, and an interrupted or failed run leaves the target as it was. A lock file
/// beside the target refuses a second run into the same directory while the first is live.

#include <filesystem>
#include <string>

namespace lookahead {

/// Stages the outputs of one run for the directory `target`.
///
/// Beside the target (same parent, so the renames stay on one file system):
///   ".<name>.lock"             holds the pid of the run that owns the target,
///   ".<name>.staging.<pid>"    the directory the run writes into (path()),
///   ".<name>.old.<pid>"        the previous target while it is being removed by Commit().
/// A lock whose pid is no longer running (a run killed with SIGKILL) is taken over, and that
/// run's staging directory removed. A target that is a symbolic link is resolved first, so
/// these sit beside the directory the link names.
///
/// Not copyable or movable. Every live StagedDirectory of the process is registered so that
/// RemoveAllStagedDirectories() (called from a signal-handling thread) can clean up.
class StagedDirectory {
 public:
  /// Creates the parent of `target` if missing, takes the lock and creates the staging
  /// directory. An existing target must be a directory that is empty or an earlier output of
  /// `program` (WhyNotReplaceableOutput: its summary.json names `program` and lists every file
  /// in it): it will be replaced whole, so a directory holding anything else is never deleted.
  /// A target that is a symbolic link is followed: the directory it names is the target (the
  /// link stays); a link to nothing is refused. `argument` names the target in messages (the
  /// flag, e.g. "--out"). A lock whose owner is still running after a short wait (a run being
  /// killed releases it a moment later) refuses the run.
  /// @throws std::invalid_argument("Invalid output directory: `<argument>` = `<target>`; must
  ///   be ...") when the target is empty, not such a directory, its parent cannot be written, or
  ///   another live run (its pid and the lock file named) holds the lock.
  StagedDirectory(std::filesystem::path target, std::string program,
                  std::string argument = "out");
  /// Without Commit(): removes the staging directory and the lock; the target is untouched.
  ~StagedDirectory();

  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  StagedDirectory(StagedDirectory&&) = delete;
  StagedDirectory& operator=(StagedDirectory&&) = delete;

  /// The directory to write into (the staging directory until Commit(), then the target).
  const std::filesystem::path& path() const { return staging_; }
  /// The directory the run's outputs end up in.
  const std::filesystem::path& target() const { return target_; }

  /// Puts the staged directory in the target's place (an atomic exchange where the system
  /// has renameat2, else two renames), removes the previous target and releases the lock.
  /// @throws std::runtime_error naming the paths when a rename fails (staging kept for the
  ///   destructor to remove); std::logic_error if called twice.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path lock_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

/// Removes every live StagedDirectory's staging directory and lock (best effort, no throw).
/// For a signal-handling thread just before the process exits; the objects are not usable
/// afterwards.
void RemoveAllStagedDirectories() noexcept;

/// Installs, once per process, SIGINT and SIGTERM handlers whose thread removes every live
/// StagedDirectory (RemoveAllStagedDirectories), writes "<program>: interrupted by SIGINT; the
/// outputs of this run were removed" to stderr and exits with 128 + the signal (130, 143), so
/// that an interrupted run leaves its --out as it was. Later calls do nothing.
/// @param program the name that starts the message (the study's).
void RemoveStagedDirectoriesOnInterrupt(const std::string& program);

}  // namespace lookahead
