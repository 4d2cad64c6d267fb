#pragma once
/// @file
/// A Plant written in Python: the trampoline behind `class MyPlant(lookahead.Plant)`.

#include <pybind11/pybind11.h>

#include <atomic>
#include <optional>
#include <string>

#include "lookahead/systems/plant.h"

namespace lookahead::python {

namespace py = pybind11;

/// x' = f(t, x, u), y = h(x) with f, h and, optionally, their Jacobians written as methods of a
/// Python subclass of lookahead.Plant:
///   f(t, x, u) -> n values;  h(x) -> p values;
///   jacobians(t, x, u) -> (df/dx (n x n), df/du (n x k));  output_jacobian(x) -> dh/dx (p x n).
/// Without jacobians / output_jacobian the library's central differences are used.
///
/// Every call from C++ takes the GIL (py::gil_scoped_acquire), so the plant works inside
/// simulations that released it and from the library's worker threads (calls are serialised by
/// the GIL). x and u are passed as new NumPy arrays (copies): the library's integrators pass
/// views of their scratch, which the next stage overwrites, so a view kept by the method would
/// change under it. Results are checked for shape and copied into the library's storage.
///
/// Slow by nature: a Python call per right-hand side (see lib/python/README.md for the cost
/// per lookahead); meant for prototyping a model, then an expression plant or a C++ Plant.
class PythonPlant : public Plant {
 public:
  /// @throws std::invalid_argument when n < 1, k < 0 or p < 0 (p defaults to k).
  PythonPlant(int state_dimension, int input_dimension, std::optional<int> output_dimension,
              std::string name);

  std::string name() const override { return name_; }
  int state_dimension() const override { return state_dimension_; }
  int input_dimension() const override { return input_dimension_; }
  int output_dimension() const override { return output_dimension_; }

  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override;
  bool has_analytic_jacobians() const override;
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u, MatrixRef dfdx,
                         MatrixRef dfdu) const override;
  void Output(const VectorConstRef& x, VectorRef y) const override;
  bool has_analytic_output_jacobian() const override;
  void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const override;

 private:
  // The subclass's method `name`, or an empty function when it does not override it.
  py::function Override(const char* name) const;
  // Whether the subclass overrides `name`, looked up once (-1: not yet).
  bool Overrides(const char* name, std::atomic<int>& cache) const;

  std::string name_;
  int state_dimension_;
  int input_dimension_;
  int output_dimension_;
  mutable std::atomic<int> has_jacobians_{-1};
  mutable std::atomic<int> has_output_jacobian_{-1};
};

}  // namespace lookahead::python
