#pragma once
/// @file
/// Where the rows of a sweep arrive (from this process's threads, or from other MPI ranks on
/// rank 0): each is kept in its grid slot, appended to the checkpoint and counted in the
/// progress, under one lock.

#include <cstddef>
#include <mutex>
#include <optional>
#include <vector>

#include "lookahead/sweep/sweep_checkpoint.h"
#include "lookahead/sweep/sweep_progress.h"
#include "lookahead/sweep/sweep_row.h"

namespace lookahead {

/// The rows of a grid of `point_count` points. Thread-safe.
class SweepCollector {
 public:
  /// @param checkpoint, progress optional (nullptr: none); referenced, must outlive this.
  ///   The checkpoint's resumed rows are taken in at once (not appended again).
  /// @param point_count the grid's size.
  /// @param value_count values per row.
  SweepCollector(std::size_t point_count, std::size_t value_count, SweepCheckpoint* checkpoint,
                 SweepProgress* progress);

  /// Keeps a row: a second row of the same index is ignored.
  /// @throws std::invalid_argument for an index out of range or a wrong number of values;
  ///   what SweepCheckpoint::Append throws.
  void Add(SweepRow row);
  /// The indices without a row, in increasing order.
  std::vector<std::size_t> Missing() const;
  /// The number of rows kept, resumed ones included.
  std::size_t done() const;
  /// True when every point has its row.
  bool complete() const;
  /// The rows in grid order. @throws std::logic_error unless complete().
  std::vector<SweepRow> Rows() const;

 private:
  mutable std::mutex mutex_;
  std::size_t value_count_;
  SweepCheckpoint* checkpoint_;
  SweepProgress* progress_;
  std::vector<std::optional<SweepRow>> rows_;
  std::size_t done_ = 0;
};

}  // namespace lookahead
