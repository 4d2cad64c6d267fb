#pragma once
/// @file
/// The checkpoint of a sweep: a text file to which every finished row is appended and flushed
/// as it arrives, read back when the same sweep starts again, so that a sweep killed at any
/// moment loses no finished point. The first two lines identify the sweep (a format line and
/// the caller's fingerprint: the case, the grid, what is computed); a checkpoint of another
/// sweep is refused. Every row line ends in a tab and the SweepTextDigest of the row's text
/// before it, checked when the file is read back: a row edited (to a plausible wrong number,
/// say) or corrupted after it was written is refused with its line, never resumed. A last line
/// cut short by a kill (no line break) is dropped.

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "lookahead/io/text_digest.h"
#include "lookahead/sweep/sweep_row.h"

namespace lookahead {

/// A checkpoint written by a different sweep (or not a checkpoint at all).
class SweepCheckpointMismatch : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// An open checkpoint: the rows read back, and Append for new ones. Not thread-safe (the
/// collector serialises the calls). Move-only.
class SweepCheckpoint {
 public:
  /// Opens `path`, creating it with the header when missing; otherwise reads its rows back
  /// (the first one kept when an index repeats) and cuts a partial last line off.
  /// @param fingerprint one line (line breaks become spaces) that identifies the sweep.
  /// @param value_count values per row; @param point_count the grid's size.
  /// @throws SweepCheckpointMismatch when the file's header differs from this sweep's, or a
  ///   complete line is not a row of this grid or its checksum does not match its row (the
  ///   message names the file and the line); std::runtime_error when it cannot be read or
  ///   written.
  /// @param path the checkpoint file.
  SweepCheckpoint(std::filesystem::path path, const std::string& fingerprint,
                  std::size_t value_count, std::size_t point_count);
  ~SweepCheckpoint();
  /// Takes over other's open file.
  SweepCheckpoint(SweepCheckpoint&& other) noexcept;
  SweepCheckpoint& operator=(SweepCheckpoint&&) = delete;
  SweepCheckpoint(const SweepCheckpoint&) = delete;
  SweepCheckpoint& operator=(const SweepCheckpoint&) = delete;

  /// The rows the file held when opened.
  const std::vector<SweepRow>& resumed() const { return resumed_; }
  /// Appends one line and flushes it to the operating system (a killed process loses nothing
  /// appended; a crash of the machine may lose what the kernel had not written yet).
  /// @throws std::runtime_error when the write fails.
  void Append(const SweepRow& row);
  /// Closes and deletes the file (the sweep is complete and its outputs are written).
  void Remove();

  /// The checkpoint file.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::vector<SweepRow> resumed_;
};

/// The checkpoint's first line (format 2: rows with a checksum; a format-1 file is another
/// sweep's).
inline constexpr const char* kSweepCheckpointFormat = "# lookahead sweep checkpoint, format 2";

}  // namespace lookahead
