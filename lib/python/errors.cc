// The library's numerical failures as Python exceptions. std::invalid_argument (a caller's
// mistake: wrong shape, NaN, unknown name) needs nothing here: pybind11 raises it as ValueError
// with the C++ message.
#include "lookahead/core/errors.h"

#include <exception>

#include "bindings.h"

namespace lookahead::python {

namespace {

constexpr const char* kSolverErrorDoc =
    "A numerical solver failed (lookahead::SolverError): which scheme, the solver's flag, the\n"
    "time reached and the step. Attributes: scheme (e.g. 'cvodes-bdf'), flag_name (e.g.\n"
    "'CV_TOO_MUCH_WORK'), flag (the solver's numeric return flag, 0 when the failure is not a\n"
    "solver flag), time (the time the solver had reached; inside a closed loop, the loop time\n"
    "of the prediction), step (the last step size tried, 0 when unknown).";

constexpr const char* kSingularJacobianErrorDoc =
    "The controller's Jacobian dg/du is singular to the working threshold\n"
    "(lookahead::SingularJacobianError): its estimated reciprocal condition number is below the\n"
    "configured minimum (or not finite), so the Newton-Raphson direction cannot be trusted.\n"
    "Attributes: time (the time t at which dg/du was evaluated), reciprocal_condition (the\n"
    "estimate of 1 / cond(dg/du)), threshold (the minimum the controller accepts), and, as\n"
    "SolverError has them, flag_name = 'SINGULAR_JACOBIAN' and flag = 0.";

// Created once and never destroyed: the types must outlive every instance, and the interpreter
// may be finalised before static destructors run.
PyObject* solver_error_type = nullptr;
PyObject* singular_jacobian_error_type = nullptr;

// Raises type(message) with the attributes set on the instance.
template <typename SetAttributes>
void Raise(PyObject* type, const char* message, SetAttributes&& set_attributes) {
  py::object instance = py::reinterpret_borrow<py::object>(type)(message);
  set_attributes(instance);
  PyErr_SetObject(type, instance.ptr());
}

void TranslateLibraryErrors(std::exception_ptr pending) {
  try {
    if (pending) std::rethrow_exception(pending);
  } catch (const SolverError& error) {
    Raise(solver_error_type, error.what(), [&](py::object& instance) {
      instance.attr("scheme") = error.scheme();
      instance.attr("flag_name") = error.flag_name();
      instance.attr("flag") = error.flag();
      instance.attr("time") = error.time();
      instance.attr("step") = error.step();
    });
  } catch (const SingularJacobianError& error) {
    Raise(singular_jacobian_error_type, error.what(), [&](py::object& instance) {
      instance.attr("time") = error.time();
      instance.attr("reciprocal_condition") = error.reciprocal_condition();
      instance.attr("threshold") = error.threshold();
      instance.attr("flag_name") = "SINGULAR_JACOBIAN";
      instance.attr("flag") = 0;
    });
  }
}

}  // namespace

void BindErrors(py::module_& module) {
  solver_error_type = PyErr_NewExceptionWithDoc("lookahead.SolverError", kSolverErrorDoc,
                                                PyExc_RuntimeError, nullptr);
  singular_jacobian_error_type = PyErr_NewExceptionWithDoc(
      "lookahead.SingularJacobianError", kSingularJacobianErrorDoc, PyExc_RuntimeError, nullptr);
  if (!solver_error_type || !singular_jacobian_error_type) throw py::error_already_set();
  module.add_object("SolverError", py::handle(solver_error_type));
  module.add_object("SingularJacobianError", py::handle(singular_jacobian_error_type));
  py::register_exception_translator(&TranslateLibraryErrors);
}

}  // namespace lookahead::python
