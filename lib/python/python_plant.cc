#include "python_plant.h"

#include <utility>

#include "conversions.h"
#include "lookahead/core/validation.h"

namespace lookahead::python {

namespace {

constexpr const char* kContext = "Plant";

[[noreturn]] void ThrowNotImplemented(const char* method) {
  PyErr_SetString(PyExc_NotImplementedError,
                  (std::string("a subclass of lookahead.Plant must define ") + method).c_str());
  throw py::error_already_set();
}

// The method's result as float64, its shape checked: ValueError "Plant.f returned shape (3,);
// must be (2,)".
py::array_t<double, py::array::forcecast> Result(const py::object& value, const char* method,
                                                 Eigen::Index rows, Eigen::Index cols,
                                                 bool is_vector) {
  const py::array converted = EnsureArray(value, py::dtype::of<double>(), py::array::forcecast);
  using ResultArray = py::array_t<double, py::array::forcecast>;
  auto array = converted ? ResultArray::ensure(converted)
                         : py::reinterpret_steal<ResultArray>(py::handle());  // none
  bool shape_ok = static_cast<bool>(array);
  if (shape_ok && is_vector) shape_ok = array.ndim() == 1 && array.shape(0) == rows;
  if (shape_ok && !is_vector) {
    shape_ok = array.ndim() == 2 && array.shape(0) == rows && array.shape(1) == cols;
  }
  if (!shape_ok) {  // the message is built only here: this runs once per right-hand side
    const std::string expected =
        is_vector ? "(" + std::to_string(rows) + ",)"
                  : "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")";
    std::string got = "a " + std::string(py::str(py::type::handle_of(value).attr("__name__")));
    if (array) got = "shape " + std::string(py::str(array.attr("shape")));
    throw py::value_error(std::string("Plant.") + method + " returned " + got + "; must be " +
                          expected);
  }
  return array;
}

void CopyVector(const py::object& value, const char* method, VectorRef out) {
  const auto array = Result(value, method, out.size(), 1, true);
  const auto entries = array.unchecked<1>();
  for (Eigen::Index i = 0; i < out.size(); ++i) out(i) = entries(i);
}

void CopyMatrix(const py::object& value, const char* method, MatrixRef out) {
  const auto array = Result(value, method, out.rows(), out.cols(), false);
  const auto entries = array.unchecked<2>();
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    for (Eigen::Index j = 0; j < out.cols(); ++j) out(i, j) = entries(i, j);
  }
}

}  // namespace

PythonPlant::PythonPlant(int state_dimension, int input_dimension,
                         std::optional<int> output_dimension, std::string name)
    : name_(std::move(name)),
      state_dimension_(state_dimension),
      input_dimension_(input_dimension),
      output_dimension_(output_dimension.value_or(input_dimension)) {
  if (state_dimension_ < 1) {
    ThrowInvalidArgument(kContext, "state_dimension", std::to_string(state_dimension_), ">= 1");
  }
  if (input_dimension_ < 0) {
    ThrowInvalidArgument(kContext, "input_dimension", std::to_string(input_dimension_), ">= 0");
  }
  if (output_dimension_ < 0) {
    ThrowInvalidArgument(kContext, "output_dimension", std::to_string(output_dimension_), ">= 0");
  }
}

py::function PythonPlant::Override(const char* name) const {
  return py::get_override(static_cast<const Plant*>(this), name);
}

bool PythonPlant::Overrides(const char* name, std::atomic<int>& cache) const {
  int known = cache.load(std::memory_order_relaxed);
  if (known < 0) {
    py::gil_scoped_acquire gil;
    known = Override(name) ? 1 : 0;
    cache.store(known, std::memory_order_relaxed);
  }
  return known == 1;
}

void PythonPlant::Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                           VectorRef xdot) const {
  py::gil_scoped_acquire gil;
  const py::function f = Override("f");
  if (!f) ThrowNotImplemented("f(t, x, u)");
  CopyVector(f(t, VectorCopy(x), VectorCopy(u)), "f", xdot);
}

bool PythonPlant::has_analytic_jacobians() const { return Overrides("jacobians", has_jacobians_); }

void PythonPlant::DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                                    MatrixRef dfdx, MatrixRef dfdu) const {
  if (!has_analytic_jacobians()) {
    Plant::DynamicsJacobians(t, x, u, dfdx, dfdu);  // central differences of f
    return;
  }
  py::gil_scoped_acquire gil;
  const py::object result = Override("jacobians")(t, VectorCopy(x), VectorCopy(u));
  if (!py::isinstance<py::tuple>(result) || py::len(result) != 2) {
    throw py::value_error("Plant.jacobians returned " +
                          std::string(py::str(py::type::handle_of(result).attr("__name__"))) +
                          "; must be a tuple (df_dx, df_du)");
  }
  const auto pair = py::reinterpret_borrow<py::tuple>(result);
  CopyMatrix(pair[0], "jacobians (df_dx)", dfdx);
  CopyMatrix(pair[1], "jacobians (df_du)", dfdu);
}

void PythonPlant::Output(const VectorConstRef& x, VectorRef y) const {
  py::gil_scoped_acquire gil;
  const py::function h = Override("h");
  if (!h) ThrowNotImplemented("h(x)");
  CopyVector(h(VectorCopy(x)), "h", y);
}

bool PythonPlant::has_analytic_output_jacobian() const {
  return Overrides("output_jacobian", has_output_jacobian_);
}

void PythonPlant::OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const {
  if (!has_analytic_output_jacobian()) {
    Plant::OutputJacobian(x, dhdx);  // central differences of h
    return;
  }
  py::gil_scoped_acquire gil;
  CopyMatrix(Override("output_jacobian")(VectorCopy(x)), "output_jacobian", dhdx);
}

}  // namespace lookahead::python
