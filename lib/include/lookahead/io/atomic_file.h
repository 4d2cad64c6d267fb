#pragma once
/// @file
/// Atomic file output: content goes to a temporary file in the target's directory and is then
/// renamed over the target, so a reader never sees a half-written file and an interrupted run
/// never leaves a truncated result behind. Also the check of a study's output directory.

#include <filesystem>
#include <fstream>
#include <ostream>
#include <string_view>

namespace lookahead {

/// A temporary name next to `target`: "<dir>/.<name>.tmp.<pid>.<counter>", unique within the
/// process (the counter is atomic) and across processes (the pid). Nothing is created.
std::filesystem::path MakeTemporaryPath(const std::filesystem::path& target);

/// Writes `content` to `path` atomically: to MakeTemporaryPath(path), flushed and checked,
/// then renamed over `path` (replacing an existing file).
/// @throws std::runtime_error naming the path and the system's error text when the temporary
///         cannot be created or written or the rename fails; the temporary is removed first.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

/// Creates `dir` (and its parents) if missing and checks that a file can be created in it, by
/// creating and removing a probe file.
/// @throws std::invalid_argument("Invalid output directory: out = `<dir>`; must be a writable
///         directory (`<reason>`)") when it cannot be created, is not a directory, or is not
///         writable.
void EnsureWritableDirectory(const std::filesystem::path& dir);

/// RAII writer for large outputs: the constructor opens a temporary next to the target,
/// stream() receives the content, Commit() flushes, checks and renames it over the target.
/// Destroying the writer without Commit() (e.g. during exception unwinding) removes the
/// temporary and leaves the target untouched. Not copyable or movable.
class AtomicFileWriter {
 public:
  /// @param path the final file; its directory must exist.
  /// @throws std::runtime_error naming the path and the error text if the temporary cannot be
  ///         opened.
  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();

  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  AtomicFileWriter(AtomicFileWriter&&) = delete;
  AtomicFileWriter& operator=(AtomicFileWriter&&) = delete;

  /// The stream writing the temporary file (binary mode: no newline translation).
  /// @throws std::logic_error after Commit().
  std::ostream& stream();

  /// Flushes and closes the temporary, checks every write succeeded, renames it over path().
  /// @throws std::runtime_error (temporary removed) on any failure;
  ///         std::logic_error if called twice.
  void Commit();

  /// The final file.
  const std::filesystem::path& path() const { return path_; }
  /// The temporary file being written (gone after Commit() or destruction).
  const std::filesystem::path& temporary_path() const { return temporary_path_; }
  /// True once Commit() succeeded.
  bool committed() const { return committed_; }

 private:
  // Removes the temporary, ignoring errors (used on failure paths).
  void Discard() noexcept;

  std::filesystem::path path_;
  std::filesystem::path temporary_path_;
  std::ofstream stream_;
  bool committed_ = false;
  bool finished_ = false;
};

}  // namespace lookahead
