#pragma once
/// @file
/// Progress of a sweep on a stream (stderr): points done of the total, the rate of this run and
/// the estimated time left, one line at most every `interval` and a last one at the end.

#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

namespace lookahead {

/// "[sweep] 120/2000 points (20 resumed), 35.2 points/s, about 53 s left". Not thread-safe
/// (the collector serialises the calls).
class SweepProgress {
 public:
  /// @param out must outlive this object; @param resumed points already done from a checkpoint.
  /// @param label the name in the line's "[label]" prefix, e.g. "sweep".
  /// @param total the grid's size.
  /// @param interval the least time between two lines.
  SweepProgress(std::ostream& out, std::string label, std::size_t total, std::size_t resumed,
                std::chrono::milliseconds interval = std::chrono::milliseconds(2000));

  /// Records that `done` points (resumed ones included) are finished; prints when the
  /// interval has passed since the last line.
  void Update(std::size_t done);
  /// Prints the final line ("... done in 12.3 s") once.
  void Finish();

  /// The line for `done` points after `seconds` of this run (for tests).
  std::string Line(std::size_t done, double seconds) const;

 private:
  std::ostream& out_;
  std::string label_;
  std::size_t total_;
  std::size_t resumed_;
  std::chrono::milliseconds interval_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_line_;
  std::size_t done_;
  bool finished_ = false;
};

}  // namespace lookahead
