#pragma once
/// @file
/// NumPy and Eigen at the module's boundary. Arguments: a contiguous float64 array is read in
/// place (no copy); anything else that NumPy can turn into float64 (lists, other dtypes,
/// non-contiguous views) is converted once; the rest is refused with ValueError naming the
/// argument. Results: NumPy views of storage owned by a Python object (read-only, no copy), or
/// new arrays where the C++ storage is overwritten by the next call (documented as copies).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_config.h"

namespace lookahead::python {

namespace py = pybind11;

/// A real-number argument as the caller passed it (any object; help() shows `float`), converted
/// in the binding by RealArgument with its name, so that a bad value is refused naming it.
struct Real {
  py::object value;
};
/// An integer argument as the caller passed it (help() shows `int`), converted by
/// IntegerArgument with its name and accepted range.
struct Integer {
  py::object value;
};

/// The one conversion of a number argument: a Python int or float, or anything with
/// __float__ / __index__ (NumPy scalars). Refused with ValueError naming `name` and the value:
/// None, a bool, a complex number (also with a zero imaginary part), a str or other non-number,
/// an int beyond the double range, and NaN ("t_final = nan; must be a number, not NaN"); inf is
/// passed on to the library's own checks.
double RealArgument(py::handle value, std::string_view name);
double RealArgument(const Real& value, std::string_view name);
/// None as nullopt, anything else as RealArgument.
std::optional<double> OptionalRealArgument(const std::optional<Real>& value, std::string_view name);

/// The one conversion of an integer argument: a Python int or an object with __index__ (NumPy
/// integers) in [min, max]. Refused with ValueError naming `name`, the value and the range:
/// None, a bool, a float (also 100.0), a complex number, a str, a value out of the range
/// ("step_count = 1000000000000; must be an integer in [1, 2147483647]").
std::int64_t IntegerArgument(py::handle value, std::string_view name, std::int64_t min,
                             std::int64_t max);
/// IntegerArgument in [min, max] (default the range of int), as an int.
int IntArgument(const Integer& value, std::string_view name,
                int min = std::numeric_limits<int>::min(), int max = std::numeric_limits<int>::max());
/// None as nullopt, anything else as IntArgument.
std::optional<int> OptionalIntArgument(const std::optional<Integer>& value, std::string_view name,
                                       int min = std::numeric_limits<int>::min(),
                                       int max = std::numeric_limits<int>::max());

template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

/// RealArgument or IntegerArgument (in the range of T) for a value of type T: double, int,
/// long or an optional of one (None as nullopt).
template <typename T>
T NumberArgument(py::handle value, std::string_view name) {
  if constexpr (IsOptional<T>::value) {
    if (value.is_none()) return std::nullopt;
    return NumberArgument<typename T::value_type>(value, name);
  } else if constexpr (std::is_floating_point_v<T>) {
    return RealArgument(value, name);
  } else {
    return static_cast<T>(IntegerArgument(value, name, std::numeric_limits<T>::min(),
                                          std::numeric_limits<T>::max()));
  }
}

/// def_readwrite of a number field whose setter goes through NumberArgument, so that
/// `config.step_count = 10**12` is a ValueError naming the field, not a bare TypeError.
template <typename Class, typename T, typename... Options>
void DefNumberField(py::class_<Class, Options...>& type, const char* name, T Class::*member,
                    const char* doc = "") {
  type.def_property(
      name, [member](const Class& self) { return self.*member; },
      [member, name](Class& self, py::handle value) {
        self.*member = NumberArgument<T>(value, name);
      },
      doc);
}

/// NumPy's conversion of value to an array (PyArray_FromAny with `dtype`, e.g.
/// py::dtype::of<double>(), or the dtype NumPy infers when None, and pybind11's array flags):
/// empty when NumPy cannot convert it (an Exception, cleared), as pybind11's ensure() does;
/// unlike ensure(), an exception that is not an Exception (the KeyboardInterrupt of a signal
/// handler that ran during the conversion) is raised, not swallowed.
py::array EnsureArray(py::handle value, const std::optional<py::dtype>& dtype, int flags);

/// A 1-D argument (a number counts as a vector of size 1), held without a copy when the caller
/// passed a contiguous float64 array. Entries must be real numbers (float, int or NumPy real
/// dtypes): a complex array, None, a bool or a str inside is refused naming the entry
/// ("x0[1] is None; must be a number"), never converted with a warning.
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

namespace pybind11::detail {

// Real and Integer take any object; the binding converts it with the argument's name.
template <>
struct type_caster<lookahead::python::Real> {
  PYBIND11_TYPE_CASTER(lookahead::python::Real, const_name("float"));
  bool load(handle source, bool) {
    value.value = reinterpret_borrow<object>(source);
    return true;
  }
  static handle cast(const lookahead::python::Real& source, return_value_policy, handle) {
    return source.value.inc_ref();
  }
};

template <>
struct type_caster<lookahead::python::Integer> {
  PYBIND11_TYPE_CASTER(lookahead::python::Integer, const_name("int"));
  bool load(handle source, bool) {
    value.value = reinterpret_borrow<object>(source);
    return true;
  }
  static handle cast(const lookahead::python::Integer& source, return_value_policy, handle) {
    return source.value.inc_ref();
  }
};

}  // namespace pybind11::detail
