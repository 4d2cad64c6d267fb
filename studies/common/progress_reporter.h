#pragma once
/// @file
/// A one-line progress display on stderr for long studies.

#include <chrono>
#include <iostream>
#include <ostream>
#include <string>

namespace lookahead {

/// Shows "\r[<study>] <label> i/n (<elapsed> s)" and rewrites it in place, at most once per
/// `min_interval` (5 times a second by default) plus always the last item; Finish() (or the
/// destructor) ends the line with a newline. Not thread-safe.
class ProgressReporter {
 public:
  /// @param study the study's name; @param label what is counted (e.g. "cases");
  /// @param total the number of items, >= 0; @param out the stream (must outlive this object).
  ProgressReporter(std::string study, std::string label, long long total,
                   std::ostream& out = std::cerr,
                   std::chrono::milliseconds min_interval = std::chrono::milliseconds(200));
  ~ProgressReporter();

  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Records that `done` items are finished (0 <= done <= total is not enforced; a count past
  /// the total is shown as is). Prints when the interval has passed or done == total.
  void Update(long long done);
  /// Update(done() + 1).
  void Advance() { Update(done_ + 1); }
  /// Prints the final state if it was not shown and ends the line; later calls do nothing.
  void Finish();

  long long done() const { return done_; }
  /// Number of times the line was written (for tests).
  int lines_written() const { return lines_written_; }

 private:
  void Print();

  std::string study_;
  std::string label_;
  long long total_;
  std::ostream& out_;
  std::chrono::milliseconds min_interval_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  long long done_ = 0;
  long long printed_done_ = -1;
  int lines_written_ = 0;
  bool finished_ = false;
};

}  // namespace lookahead
