#include "lookahead/core/interruption.h"

#include <atomic>
#include <thread>
#include <utility>

namespace lookahead {

// One installed check: who may call it, how often, and whether it asked to stop.
struct InterruptionState {
  InterruptionCheck check;
  std::chrono::steady_clock::duration interval;
  std::thread::id owner;
  std::chrono::steady_clock::time_point last_call;
  std::atomic<bool> stop{false};
};

namespace {

thread_local std::shared_ptr<InterruptionState> current_interruption;

}  // namespace

ScopedInterruptionCheck::ScopedInterruptionCheck(InterruptionCheck check,
                                                 std::chrono::steady_clock::duration interval)
    : state_(std::make_shared<InterruptionState>()),
      previous_(std::exchange(current_interruption, nullptr)) {
  state_->check = std::move(check);
  state_->interval = interval;
  state_->owner = std::this_thread::get_id();
  state_->last_call = std::chrono::steady_clock::now();
  current_interruption = state_;
}

ScopedInterruptionCheck::~ScopedInterruptionCheck() {
  current_interruption = std::move(previous_);
}

bool ScopedInterruptionCheck::stopped() const { return state_->stop.load(); }

std::shared_ptr<InterruptionState> CurrentInterruption() { return current_interruption; }

ForwardedInterruption::ForwardedInterruption(std::shared_ptr<InterruptionState> state)
    : previous_(std::exchange(current_interruption, std::move(state))) {}

ForwardedInterruption::~ForwardedInterruption() { current_interruption = std::move(previous_); }

bool InterruptionRequested() {
  InterruptionState* state = current_interruption.get();
  if (!state) return false;
  if (state->stop.load(std::memory_order_relaxed)) return true;
  if (state->owner != std::this_thread::get_id()) return false;
  const auto now = std::chrono::steady_clock::now();
  if (now - state->last_call < state->interval) return false;
  state->last_call = now;
  if (state->check()) state->stop.store(true);
  return state->stop.load();
}

void PollInterruption(const char* where) {
  if (InterruptionRequested()) throw InterruptedError(std::string(where) + ": interrupted");
}

}  // namespace lookahead
