#include "lookahead/sweep/sweep_collector.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace lookahead {

SweepCollector::SweepCollector(std::size_t point_count, std::size_t value_count,
                               SweepCheckpoint* checkpoint, SweepProgress* progress)
    : value_count_(value_count), checkpoint_(checkpoint), progress_(progress),
      rows_(point_count) {
  if (!checkpoint_) return;
  for (const SweepRow& row : checkpoint_->resumed()) {
    if (row.index < rows_.size() && !rows_[row.index]) {
      rows_[row.index] = row;
      ++done_;
    }
  }
}

void SweepCollector::Add(SweepRow row) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (row.index >= rows_.size() || row.values.size() != value_count_) {
    throw std::invalid_argument("SweepCollector::Add: row " + std::to_string(row.index) +
                                " with " + std::to_string(row.values.size()) +
                                " values; the grid has " + std::to_string(rows_.size()) +
                                " points of " + std::to_string(value_count_) + " values");
  }
  if (rows_[row.index]) return;
  if (checkpoint_) checkpoint_->Append(row);
  rows_[row.index] = std::move(row);
  ++done_;
  if (progress_) progress_->Update(done_);
}

std::vector<std::size_t> SweepCollector::Missing() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (!rows_[i]) missing.push_back(i);
  }
  return missing;
}

std::size_t SweepCollector::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

bool SweepCollector::complete() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_ == rows_.size();
}

std::vector<SweepRow> SweepCollector::Rows() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_ != rows_.size()) {
    throw std::logic_error("SweepCollector::Rows: " + std::to_string(rows_.size() - done_) +
                           " points have no row yet");
  }
  std::vector<SweepRow> rows;
  rows.reserve(rows_.size());
  for (const std::optional<SweepRow>& row : rows_) rows.push_back(*row);
  return rows;
}

}  // namespace lookahead
