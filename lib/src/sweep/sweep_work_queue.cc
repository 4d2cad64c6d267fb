#include "lookahead/sweep/sweep_work_queue.h"

#include <stdexcept>

namespace lookahead {

SweepWorkQueue::SweepWorkQueue(const std::vector<std::size_t>& indices)
    : indices_(indices.begin(), indices.end()), closed_(true) {}

void SweepWorkQueue::Push(const std::vector<std::size_t>& indices) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) throw std::logic_error("SweepWorkQueue::Push after Close");
    indices_.insert(indices_.end(), indices.begin(), indices.end());
  }
  ready_.notify_all();
}

void SweepWorkQueue::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

std::optional<std::size_t> SweepWorkQueue::Pop() {
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait(lock, [this] { return closed_ || !indices_.empty(); });
  if (indices_.empty()) return std::nullopt;
  const std::size_t index = indices_.front();
  indices_.pop_front();
  return index;
}

std::vector<std::size_t> SweepWorkQueue::TryTake(std::size_t count) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::size_t> taken;
  while (taken.size() < count && !indices_.empty()) {
    taken.push_back(indices_.front());
    indices_.pop_front();
  }
  return taken;
}

std::size_t SweepWorkQueue::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return indices_.size();
}

bool SweepWorkQueue::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

}  // namespace lookahead
