#pragma once
/// @file
/// NumPy and Eigen at the module's boundary. Arguments: a contiguous float64 array is read in
/// place (no copy); anything else that NumPy can turn into float64 (lists, other dtypes,
/// non-contiguous views) is converted once; the rest is refused with ValueError naming the
/// argument. Results: NumPy views of storage owned by a Python object (read-only, no copy), or
/// new arrays where the C++ storage is overwritten by the next call (documented as copies).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <string_view>

#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_config.h"

namespace lookahead::python {

namespace py = pybind11;

/// A 1-D argument (a number counts as a vector of size 1), held without a copy when the caller
/// passed a contiguous float64 array.
class VectorArgument {
 public:
  /// @throws py::value_error naming `name` when value is not a number or a 1-D array of numbers.
  VectorArgument(py::handle value, std::string_view name);

  /// The values, in place.
  Eigen::Map<const Vector> view() const;
  Vector copy() const { return view(); }
  Eigen::Index size() const { return static_cast<Eigen::Index>(array_.size()); }

 private:
  py::array_t<double, py::array::c_style | py::array::forcecast> array_;
};

/// A 2-D argument copied into an Eigen matrix (the C++ objects own their matrices).
/// @throws py::value_error naming `name` when value is not a 2-D array of numbers.
Matrix MatrixArgument(py::handle value, std::string_view name);

/// Checks size == expected and every entry finite; the message has the library's shape
/// ("Invalid <context>: <name> size = 3; must be 2").
/// @throws std::invalid_argument (ValueError in Python).
void RequireVector(std::string_view context, std::string_view name, const VectorArgument& value,
                   Eigen::Index expected);

/// A read-only 1-D NumPy view of `values`, kept valid by holding `owner`.
py::array VectorView(const double* values, Eigen::Index size, py::handle owner);
/// A read-only 2-D NumPy view (column-major, as Eigen stores it) of `matrix`, kept valid by
/// holding `owner`.
py::array MatrixView(const Matrix& matrix, py::handle owner);

/// A new NumPy array with a copy of the values.
py::array VectorCopy(const VectorConstRef& values);
/// A new NumPy array (rows x cols) with a copy of the values.
py::array MatrixCopy(const MatrixConstRef& matrix);

/// An integrator argument: an IntegratorConfig, a scheme name (its default settings) or None
/// (`fallback`). @throws py::value_error naming `name` for another type.
IntegratorConfig IntegratorArgument(py::handle value, std::string_view name,
                                    const IntegratorConfig& fallback);

/// value when it names a derivative method (integrator, finite-difference, analytic).
/// @throws py::value_error "<name>: <the library's message listing the valid names>".
std::string DerivativeMethodArgument(const std::string& value, std::string_view name);

}  // namespace lookahead::python
