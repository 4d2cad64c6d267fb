#include "common/progress_reporter.h"

#include <cstdio>

namespace lookahead {

ProgressReporter::ProgressReporter(std::string study, std::string label, long long total,
                                   std::ostream& out, std::chrono::milliseconds min_interval)
    : study_(std::move(study)),
      label_(std::move(label)),
      total_(total),
      out_(out),
      min_interval_(min_interval),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

ProgressReporter::~ProgressReporter() { Finish(); }

void ProgressReporter::Update(long long done) {
  if (finished_) return;
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  if (done_ == total_ || lines_written_ == 0 || now - last_print_ >= min_interval_) Print();
}

void ProgressReporter::Finish() {
  if (finished_) return;
  if (printed_done_ != done_) Print();
  out_ << "\n";
  out_.flush();
  finished_ = true;
}

void ProgressReporter::Print() {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  char seconds[32];
  std::snprintf(seconds, sizeof(seconds), "%.1f", elapsed);
  out_ << "\r[" << study_ << "] " << label_ << " " << done_ << "/" << total_ << " (" << seconds
       << " s)";
  out_.flush();
  last_print_ = now;
  printed_done_ = done_;
  ++lines_written_;
}

}  // namespace lookahead
