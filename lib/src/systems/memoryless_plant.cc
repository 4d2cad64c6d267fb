#include "lookahead/systems/memoryless_plant.h"

#include <cmath>
#include <utility>

#include "lookahead/core/validation.h"

namespace lookahead {

FunctionMemorylessPlant::FunctionMemorylessPlant(std::string name, int dimension, Function g,
                                                 JacobianFunction dg_du)
    : name_(std::move(name)), dimension_(dimension), g_(std::move(g)),
      dg_du_(std::move(dg_du)) {
  constexpr const char* kContext = "FunctionMemorylessPlant";
  if (dimension_ < 1) {
    ThrowInvalidArgument(kContext, "dimension", std::to_string(dimension_), ">= 1");
  }
  if (!g_) ThrowInvalidArgument(kContext, "g", "empty", "a callable");
  if (!dg_du_) ThrowInvalidArgument(kContext, "dg_du", "empty", "a callable");
}

void FunctionMemorylessPlant::Evaluate(const VectorConstRef& u, VectorRef y) const {
  constexpr const char* kContext = "FunctionMemorylessPlant::Evaluate";
  RequireDimension(kContext, "u", u.size(), dimension_);
  RequireDimension(kContext, "y", y.size(), dimension_);
  g_(u, y);
}

void FunctionMemorylessPlant::Jacobian(const VectorConstRef& u, MatrixRef jacobian) const {
  constexpr const char* kContext = "FunctionMemorylessPlant::Jacobian";
  RequireDimension(kContext, "u", u.size(), dimension_);
  RequireShape(kContext, "jacobian", jacobian, dimension_, dimension_);
  dg_du_(u, jacobian);
}

FunctionMemorylessPlant MakeCubicMemorylessPlant(double c) {
  RequirePositive("MakeCubicMemorylessPlant", "c", c);
  // g(u) = u^3 + c u, g'(u) = 3 u^2 + c >= c > 0.
  return FunctionMemorylessPlant(
      "cubic", 1,
      [c](const VectorConstRef& u, VectorRef y) { y[0] = u[0] * u[0] * u[0] + c * u[0]; },
      [c](const VectorConstRef& u, MatrixRef jacobian) { jacobian(0, 0) = 3.0 * u[0] * u[0] + c; });
}

FunctionMemorylessPlant MakeTanhMemorylessPlant(double c) {
  RequirePositive("MakeTanhMemorylessPlant", "c", c);
  // g(u) = tanh(u) + c u, g'(u) = 1 - tanh(u)^2 + c > c > 0.
  return FunctionMemorylessPlant(
      "tanh", 1, [c](const VectorConstRef& u, VectorRef y) { y[0] = std::tanh(u[0]) + c * u[0]; },
      [c](const VectorConstRef& u, MatrixRef jacobian) {
        const double tanh_u = std::tanh(u[0]);
        jacobian(0, 0) = 1.0 - tanh_u * tanh_u + c;
      });
}

FunctionMemorylessPlant MakeCoupledMemorylessPlant() {
  // g(u) = M u + 0.1 (sin u1, sin u2), dg/du = M + 0.1 diag(cos u1, cos u2),
  // M = [[2, 1], [0.5, 1.5]].
  constexpr double kM00 = 2.0;
  constexpr double kM01 = 1.0;
  constexpr double kM10 = 0.5;
  constexpr double kM11 = 1.5;
  constexpr double kSineWeight = 0.1;
  return FunctionMemorylessPlant(
      "coupled", 2,
      [](const VectorConstRef& u, VectorRef y) {
        y[0] = kM00 * u[0] + kM01 * u[1] + kSineWeight * std::sin(u[0]);
        y[1] = kM10 * u[0] + kM11 * u[1] + kSineWeight * std::sin(u[1]);
      },
      [](const VectorConstRef& u, MatrixRef jacobian) {
        jacobian(0, 0) = kM00 + kSineWeight * std::cos(u[0]);
        jacobian(0, 1) = kM01;
        jacobian(1, 0) = kM10;
        jacobian(1, 1) = kM11 + kSineWeight * std::cos(u[1]);
      });
}

}  // namespace lookahead
