#pragma once
/// @file
/// Ctrl-C during a long C++ call. The GIL is released while the library runs, so Python's
/// signal handlers cannot run until it returns; RunInterruptible installs the library's
/// interruption check (lookahead/core/interruption.h) for the call: every poll interval (50 ms)
/// the loop takes the GIL briefly and runs PyErr_CheckSignals. When a handler raises (the
/// default SIGINT handler: KeyboardInterrupt) the library call stops with InterruptedError and
/// that Python exception is raised from here, within a fraction of a second of the signal.

#include <pybind11/pybind11.h>

#include <memory>
#include <utility>

#include "lookahead/core/interruption.h"

namespace lookahead::python {

namespace py = pybind11;

/// The check the library polls: Python's signal handlers, the exception one raised kept.
class PythonSignalCheck {
 public:
  /// Takes the GIL, runs the pending signal handlers; true (the exception kept) when one raised.
  bool operator()();
  /// Raises the kept exception (the GIL held), or RuntimeError when there is none.
  [[noreturn]] void Raise();

 private:
  std::shared_ptr<py::error_already_set> error_;
};

/// body() with the GIL released and the signal check installed; a signal handler's exception
/// is raised when it stops the call. Called with the GIL held.
template <typename Body>
auto RunInterruptible(Body&& body) -> decltype(body()) {
  PythonSignalCheck check;
  try {
    py::gil_scoped_release release;
    const ScopedInterruptionCheck scope([&check] { return check(); });
    return std::forward<Body>(body)();
  } catch (const InterruptedError&) {
    check.Raise();
  }
}

}  // namespace lookahead::python
