#pragma once
/// @file
/// The points still to evaluate, shared by the threads of one process and, on MPI rank 0,
/// handed out to other ranks on request (dynamic load balancing: whoever is free takes the
/// next point, so a few expensive points near a boundary do not hold up the rest).

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

namespace lookahead {

/// A thread-safe queue of grid indices, in the order pushed.
class SweepWorkQueue {
 public:
  SweepWorkQueue() = default;
  /// A queue holding `indices`, closed (nothing more will come).
  explicit SweepWorkQueue(const std::vector<std::size_t>& indices);

  /// Appends indices. @throws std::logic_error after Close().
  void Push(const std::vector<std::size_t>& indices);
  /// Nothing more will be pushed: Pop returns nullopt once the queue is empty.
  void Close();
  /// The next index; blocks while the queue is empty and open.
  std::optional<std::size_t> Pop();
  /// Up to `count` indices from the front without blocking (for another rank).
  std::vector<std::size_t> TryTake(std::size_t count);

  /// The number of indices waiting.
  std::size_t size() const;
  /// True after Close().
  bool closed() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::size_t> indices_;
  bool closed_ = false;
};

}  // namespace lookahead
