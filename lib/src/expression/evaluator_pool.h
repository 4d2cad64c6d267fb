#pragma once
// Private to lookahead_expression: a pool of evaluators for a model that one evaluator cannot
// serve from two threads at once (muParser's parsers keep their stack inside).

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <utility>

namespace lookahead::expression_internal {

/// Hands out evaluators, one caller at a time each. Acquire takes the first free one with one
/// atomic exchange (no lock, no allocation); when every one is busy it makes another under a
/// lock (allocating once per level of concurrency, up to kCapacity), and beyond kCapacity a
/// temporary one for that call. Evaluators live as long as the pool.
template <class Evaluator>
class EvaluatorPool {
 public:
  static constexpr int kCapacity = 64;

  /// An evaluator held by one caller until the lease ends.
  class Lease {
   public:
    Lease(std::atomic<bool>* busy, Evaluator* evaluator) : busy_(busy), evaluator_(evaluator) {}
    explicit Lease(std::unique_ptr<Evaluator> temporary)
        : evaluator_(temporary.get()), temporary_(std::move(temporary)) {}
    ~Lease() {
      if (busy_ != nullptr) busy_->store(false, std::memory_order_release);
    }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;

    Evaluator& operator*() const { return *evaluator_; }
    Evaluator* operator->() const { return evaluator_; }

   private:
    std::atomic<bool>* busy_ = nullptr;
    Evaluator* evaluator_;
    std::unique_ptr<Evaluator> temporary_;
  };

  /// @param factory makes an evaluator; called once here (so a model that cannot be evaluated
  ///   fails when the pool is made) and again whenever every evaluator is busy.
  explicit EvaluatorPool(std::function<std::unique_ptr<Evaluator>()> factory)
      : factory_(std::move(factory)) {
    slots_[0].evaluator = factory_();
    count_.store(1, std::memory_order_release);
  }
  EvaluatorPool(const EvaluatorPool&) = delete;
  EvaluatorPool& operator=(const EvaluatorPool&) = delete;

  /// A free evaluator for the caller alone.
  Lease Acquire() const {
    const int count = count_.load(std::memory_order_acquire);
    for (int i = 0; i < count; ++i) {
      Slot& slot = slots_[i];
      if (!slot.busy.load(std::memory_order_relaxed) &&
          !slot.busy.exchange(true, std::memory_order_acquire)) {
        return Lease(&slot.busy, slot.evaluator.get());
      }
    }
    return Grow();
  }

 private:
  // One evaluator and its flag on a cache line of their own (threads taking neighbouring
  // evaluators do not share a line).
  struct alignas(64) Slot {
    std::atomic<bool> busy{false};
    std::unique_ptr<Evaluator> evaluator;
  };

  Lease Grow() const {
    const std::lock_guard<std::mutex> lock(grow_mutex_);
    const int count = count_.load(std::memory_order_relaxed);
    if (count == kCapacity) return Lease(factory_());
    Slot& slot = slots_[count];
    slot.evaluator = factory_();
    slot.busy.store(true, std::memory_order_relaxed);
    count_.store(count + 1, std::memory_order_release);  // publishes the slot
    return Lease(&slot.busy, slot.evaluator.get());
  }

  std::function<std::unique_ptr<Evaluator>()> factory_;
  mutable std::array<Slot, kCapacity> slots_;
  mutable std::atomic<int> count_{0};
  mutable std::mutex grow_mutex_;
};

}  // namespace lookahead::expression_internal
