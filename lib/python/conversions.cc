#include "conversions.h"

#include <algorithm>
#include <cmath>

#include "lookahead/core/validation.h"
#include "lookahead/prediction/derivative_method.h"

namespace lookahead::python {

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string ShapeText(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i) {
    text += std::to_string(array.shape(i));
    if (array.ndim() == 1 || i + 1 < array.ndim()) text += ",";
    if (i + 1 < array.ndim()) text += " ";
  }
  return text + ")";
}

// repr(value), shortened for a message.
std::string ShortRepr(py::handle value) {
  std::string text = py::repr(value).cast<std::string>();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

std::string TypeName(py::handle value) {
  return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
}

[[noreturn]] void ThrowBadNumber(std::string_view name, py::handle value, const std::string& why) {
  throw py::value_error(std::string(name) + " = " + ShortRepr(value) + " " + why);
}

bool IsComplexNumber(py::handle value) {
  if (PyComplex_Check(value.ptr())) return true;
  return py::module_::import("numpy").attr("iscomplexobj")(value).cast<bool>();
}

// Refuses what is not a real number (None, bool, complex, str, other objects); NaN passes.
void RequireRealNumber(py::handle value, std::string_view name) {
  if (value.is_none()) throw py::value_error(std::string(name) + " is None; must be a number");
  if (PyFloat_Check(value.ptr()) || (PyLong_Check(value.ptr()) && !PyBool_Check(value.ptr()))) {
    return;
  }
  if (PyBool_Check(value.ptr()) || py::isinstance(value, py::module_::import("numpy").attr("bool_"))) {
    ThrowBadNumber(name, value, "is a bool; must be a number");
  }
  if (IsComplexNumber(value)) ThrowBadNumber(name, value, "is complex; must be a real number");
  if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value) ||
      !PyNumber_Check(value.ptr())) {
    ThrowBadNumber(name, value, "is a " + TypeName(value) + "; must be a number");
  }
}

// "[i]" or "[i, j]" of the flat index i of an array of `shape` ("" for a 0-d one).
std::string EntryIndex(const py::array& array, py::ssize_t flat) {
  if (array.ndim() == 0) return "";
  std::vector<py::ssize_t> index(static_cast<std::size_t>(array.ndim()));
  for (py::ssize_t d = array.ndim() - 1; d >= 0; --d) {
    index[static_cast<std::size_t>(d)] = flat % array.shape(d);
    flat /= array.shape(d);
  }
  std::string text = "[";
  for (std::size_t d = 0; d < index.size(); ++d) {
    text += (d ? ", " : "") + std::to_string(index[d]);
  }
  return text + "]";
}

}  // namespace

py::array EnsureArray(py::handle value, const std::optional<py::dtype>& dtype, int flags) {
  PyObject* descriptor = dtype ? py::dtype(*dtype).release().ptr() : nullptr;  // stolen
  PyObject* result = py::detail::npy_api::get().PyArray_FromAny_(
      value.ptr(), descriptor, 0, 0, py::detail::npy_api::NPY_ARRAY_ENSUREARRAY_ | flags, nullptr);
  if (result) return py::reinterpret_steal<py::array>(result);
  if (!PyErr_ExceptionMatches(PyExc_Exception)) throw py::error_already_set();
  PyErr_Clear();
  return {};
}

namespace {

// Every entry of value, as NumPy reads it, a real number: complex, bool, str and object arrays
// (None inside a list) are refused naming the first bad entry.
void RequireRealEntries(py::handle value, std::string_view name) {
  const py::array raw = EnsureArray(value, std::nullopt, 0);
  if (!raw) return;  // NumPy cannot read it: ToDoubleArray's message
  const char kind = raw.dtype().kind();
  if (kind == 'f' || kind == 'i' || kind == 'u') return;
  const py::list entries = raw.attr("ravel")().attr("tolist")();
  if (kind == 'c') {  // the first entry with an imaginary part is named (else the first)
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (entries[i].attr("imag").cast<double>() != 0.0) {
        RequireRealNumber(entries[i], std::string(name) +
                                          EntryIndex(raw, static_cast<py::ssize_t>(i)));
      }
    }
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    RequireRealNumber(entries[i], std::string(name) +
                                      EntryIndex(raw, static_cast<py::ssize_t>(i)));
  }
}

// float64 conversion of value; ValueError naming the argument when NumPy cannot make one.
DoubleArray ToDoubleArray(py::handle value, std::string_view name, const char* expected) {
  if (value.is_none()) {
    throw py::value_error(std::string(name) + " must be " + expected + "; got None");
  }
  if (py::isinstance<py::str>(value)) {
    throw py::value_error(std::string(name) + " must be " + expected + " of numbers; got str");
  }
  RequireRealEntries(value, name);
  const py::array converted =
      EnsureArray(value, py::dtype::of<double>(), py::array::c_style | py::array::forcecast);
  DoubleArray array = converted ? DoubleArray::ensure(converted)
                                : py::reinterpret_steal<DoubleArray>(py::handle());  // none
  if (!array) {
    throw py::value_error(std::string(name) + " must be " + expected + " of numbers; got " +
                          std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  return array;
}

void MakeReadOnly(py::array& array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

}  // namespace

double RealArgument(py::handle value, std::string_view name) {
  RequireRealNumber(value, name);
  const double number = PyFloat_AsDouble(value.ptr());
  if (number == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    ThrowBadNumber(name, value, "is out of the double range");
  }
  if (std::isnan(number)) {
    throw py::value_error(std::string(name) + " = nan; must be a number, not NaN");
  }
  return number;
}

double RealArgument(const Real& value, std::string_view name) {
  return RealArgument(value.value, name);
}

std::optional<double> OptionalRealArgument(const std::optional<Real>& value,
                                           std::string_view name) {
  if (!value || value->value.is_none()) return std::nullopt;
  return RealArgument(*value, name);
}

std::int64_t IntegerArgument(py::handle value, std::string_view name, std::int64_t min,
                             std::int64_t max) {
  const std::string range = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  RequireRealNumber(value, name);
  if (!PyIndex_Check(value.ptr())) {
    ThrowBadNumber(name, value, "is a " + TypeName(value) + "; must be " + range);
  }
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) throw py::error_already_set();
  int overflow = 0;
  const long long number = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow != 0 || number < min || number > max) {
    ThrowBadNumber(name, value, "is out of range; must be " + range);
  }
  return number;
}

int IntArgument(const Integer& value, std::string_view name, int min, int max) {
  return static_cast<int>(IntegerArgument(value.value, name, min, max));
}

std::optional<int> OptionalIntArgument(const std::optional<Integer>& value, std::string_view name,
                                       int min, int max) {
  if (!value || value->value.is_none()) return std::nullopt;
  return IntArgument(*value, name, min, max);
}

VectorArgument::VectorArgument(py::handle value, std::string_view name)
    : array_(ToDoubleArray(value, name, "a 1-D array")) {
  if (array_.ndim() > 1) {
    throw py::value_error(std::string(name) + " must be a 1-D array; got shape " +
                          ShapeText(array_));
  }
}

Eigen::Map<const Vector> VectorArgument::view() const {
  return {array_.data(), static_cast<Eigen::Index>(array_.size())};
}

Matrix MatrixArgument(py::handle value, std::string_view name) {
  const DoubleArray array = ToDoubleArray(value, name, "a 2-D array");
  if (array.ndim() != 2) {
    throw py::value_error(std::string(name) + " must be a 2-D array; got shape " +
                          ShapeText(array));
  }
  const auto entries = array.unchecked<2>();
  Matrix matrix(entries.shape(0), entries.shape(1));
  for (py::ssize_t i = 0; i < entries.shape(0); ++i) {
    for (py::ssize_t j = 0; j < entries.shape(1); ++j) matrix(i, j) = entries(i, j);
  }
  return matrix;
}

void RequireVector(std::string_view context, std::string_view name, const VectorArgument& value,
                   Eigen::Index expected) {
  RequireDimension(context, name, value.size(), expected);
  RequireFinite(context, name, value.view());
}

py::array VectorView(const double* values, Eigen::Index size, py::handle owner) {
  py::array array(py::dtype::of<double>(), {static_cast<py::ssize_t>(size)},
                  {static_cast<py::ssize_t>(sizeof(double))}, values, owner);
  MakeReadOnly(array);
  return array;
}

py::array MatrixView(const Matrix& matrix, py::handle owner) {
  const auto rows = static_cast<py::ssize_t>(matrix.rows());
  const auto cols = static_cast<py::ssize_t>(matrix.cols());
  const auto item = static_cast<py::ssize_t>(sizeof(double));
  py::array array(py::dtype::of<double>(), {rows, cols},
                  {item, std::max<py::ssize_t>(rows, 1) * item}, matrix.data(), owner);
  MakeReadOnly(array);
  return array;
}

py::array VectorCopy(const VectorConstRef& values) {
  py::array_t<double> array(static_cast<py::ssize_t>(values.size()));
  std::copy(values.data(), values.data() + values.size(), array.mutable_data());
  return array;
}

py::array MatrixCopy(const MatrixConstRef& matrix) {
  py::array_t<double> array(
      {static_cast<py::ssize_t>(matrix.rows()), static_cast<py::ssize_t>(matrix.cols())});
  auto entries = array.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) entries(i, j) = matrix(i, j);
  }
  return array;
}

IntegratorConfig IntegratorArgument(py::handle value, std::string_view name,
                                    const IntegratorConfig& fallback) {
  if (value.is_none()) return fallback;
  if (py::isinstance<py::str>(value)) {
    IntegratorConfig config;
    config.name = value.cast<std::string>();
    try {
      ValidateIntegratorConfig(config);
    } catch (const std::invalid_argument& error) {
      throw py::value_error(std::string(name) + ": " + error.what());
    }
    return config;
  }
  if (py::isinstance<IntegratorConfig>(value)) return value.cast<IntegratorConfig>();
  throw py::value_error(std::string(name) + " must be an IntegratorConfig or a scheme name; got " +
                        std::string(py::str(py::type::handle_of(value).attr("__name__"))));
}

std::string DerivativeMethodArgument(const std::string& value, std::string_view name) {
  try {
    ParseDerivativeMethod(value);
  } catch (const std::invalid_argument& error) {
    throw py::value_error(std::string(name) + ": " + error.what());
  }
  return value;
}

}  // namespace lookahead::python
