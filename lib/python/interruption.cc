#include "interruption.h"

namespace lookahead::python {

bool PythonSignalCheck::operator()() {
  const py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return false;
  error_ = std::make_shared<py::error_already_set>();  // fetches and clears the exception
  return true;
}

void PythonSignalCheck::Raise() {
  if (error_) {
    error_->restore();
    throw py::error_already_set();
  }
  throw std::runtime_error("interrupted without a pending Python exception");
}

}  // namespace lookahead::python
