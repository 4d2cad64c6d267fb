#include "conversions.h"

#include <algorithm>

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

// float64 conversion of value; ValueError naming the argument when NumPy cannot make one.
DoubleArray ToDoubleArray(py::handle value, std::string_view name, const char* expected) {
  if (value.is_none()) {
    throw py::value_error(std::string(name) + " must be " + expected + "; got None");
  }
  DoubleArray array = DoubleArray::ensure(value);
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
