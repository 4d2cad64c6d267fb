#include "lookahead/sweep/sweep_progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace lookahead {

SweepProgress::SweepProgress(std::ostream& out, std::string label, std::size_t total,
                             std::size_t resumed, std::chrono::milliseconds interval)
    : out_(out),
      label_(std::move(label)),
      total_(total),
      resumed_(resumed),
      interval_(interval),
      start_(std::chrono::steady_clock::now()),
      last_line_(start_),
      done_(resumed) {}

std::string SweepProgress::Line(std::size_t done, double seconds) const {
  char text[256];
  const std::size_t computed = done - std::min(done, resumed_);
  const double rate = seconds > 0.0 ? static_cast<double>(computed) / seconds : 0.0;
  std::string line = "[" + label_ + "] " + std::to_string(done) + "/" + std::to_string(total_) +
                     " points";
  if (resumed_ > 0) line += " (" + std::to_string(resumed_) + " resumed)";
  std::snprintf(text, sizeof(text), ", %.3g points/s", rate);
  line += text;
  if (done < total_ && rate > 0.0) {
    std::snprintf(text, sizeof(text), ", about %.0f s left",
                  std::ceil(static_cast<double>(total_ - done) / rate));
    line += text;
  }
  return line;
}

void SweepProgress::Update(std::size_t done) {
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_line_ < interval_) return;
  last_line_ = now;
  out_ << Line(done, std::chrono::duration<double>(now - start_).count()) << std::endl;
}

void SweepProgress::Finish() {
  if (finished_) return;
  finished_ = true;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char text[64];
  std::snprintf(text, sizeof(text), ", done in %.1f s", seconds);
  out_ << Line(done_, seconds) << text << std::endl;
}

}  // namespace lookahead
