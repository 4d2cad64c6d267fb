#pragma once
/// @file
/// Stopping a long library call from outside it (Ctrl-C in an interpreter). The caller installs
/// a check for the calls it makes on its thread (ScopedInterruptionCheck); the long loops
/// (Simulate's intervals, the boundary searches' grids and refinements, the lookahead
/// comparison's settings and timing batches) poll it (InterruptionRequested), and once the
/// check asks to stop the call ends with InterruptedError. The library knows nothing of who
/// asks: the Python module installs a check that runs Python's signal handlers. With no check
/// installed a poll is one thread-local read.

#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace lookahead {

/// A long call stopped because the installed interruption check asked it to. Not a numerical
/// failure: Simulate lets it through rather than reporting a divergence, so an interrupted run
/// is never mistaken for a diverged one.
class InterruptedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Returns true to stop the running call. Called only on the thread that installed it, at most
/// once per poll interval, so it may take a lock (the Python module takes the GIL).
using InterruptionCheck = std::function<bool()>;

/// The poll interval of ScopedInterruptionCheck by default.
inline constexpr std::chrono::milliseconds kDefaultInterruptionInterval{50};

struct InterruptionState;

/// Installs `check` for the library calls made on this thread while it lives; the previous one
/// (nested scopes) comes back when it ends. Worker threads started by such a call see the stop
/// (ForwardedInterruption) but never call the check.
class ScopedInterruptionCheck {
 public:
  /// Installs check on the calling thread, in place of the one installed before (which is not
  /// called while this one lives).
  /// @param check non-empty; once it returns true, InterruptionRequested stays true for this
  ///   scope and the polling calls stop. First called once `interval` has passed since
  ///   construction.
  /// @param interval the least time between two calls of check (default 50 ms).
  explicit ScopedInterruptionCheck(
      InterruptionCheck check,
      std::chrono::steady_clock::duration interval = kDefaultInterruptionInterval);
  ~ScopedInterruptionCheck();
  ScopedInterruptionCheck(const ScopedInterruptionCheck&) = delete;
  ScopedInterruptionCheck& operator=(const ScopedInterruptionCheck&) = delete;

  /// True once the check has asked to stop.
  bool stopped() const;

 private:
  std::shared_ptr<InterruptionState> state_;
  std::shared_ptr<InterruptionState> previous_;
};

/// The interruption of the calling thread (null when none): what a call that starts worker
/// threads hands to each of them.
std::shared_ptr<InterruptionState> CurrentInterruption();

/// Installs a parent thread's interruption (CurrentInterruption) on a worker thread while it
/// lives: the worker's polls see the parent's stop.
class ForwardedInterruption {
 public:
  /// Installs state on the calling thread; the thread's previous interruption comes back at
  /// destruction.
  /// @param state the parent's CurrentInterruption(); null installs none (polls return false).
  explicit ForwardedInterruption(std::shared_ptr<InterruptionState> state);
  ~ForwardedInterruption();
  ForwardedInterruption(const ForwardedInterruption&) = delete;
  ForwardedInterruption& operator=(const ForwardedInterruption&) = delete;

 private:
  std::shared_ptr<InterruptionState> previous_;
};

/// Polls: on the installing thread, calls the check when the poll interval has passed since
/// its last call. True once the check has asked to stop (on any thread sharing it); false
/// without an installed check.
bool InterruptionRequested();

/// Throws InterruptedError "<where>: interrupted" when InterruptionRequested().
void PollInterruption(const char* where);

}  // namespace lookahead
