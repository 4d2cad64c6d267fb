#pragma once
/// @file
/// Inverted pendulum of paper Sec. III.B: x1' = x2, x2' = a sin(x1) - b x2 + u, y = x1.

#include <cmath>
#include <string>

#include "lookahead/systems/fixed_size_plant.h"

namespace lookahead {

/// x1 is the angle from the upper equilibrium, x2 the angular velocity; a, b > 0 in the paper
/// (a = 1, b = 0.2). Analytic Jacobians: df/dx = [[0, 1], [a cos x1, -b]], df/du = [0; 1].
/// A FixedSizePlant: the Euler and RK4 lookaheads run on the inline functions below, and
/// reference-mp on the same functions in extended precision.
class InvertedPendulumPlant final : public FixedSizePlant<InvertedPendulumPlant, 2, 1> {
 public:
  /// @throws std::invalid_argument when a or b is not finite.
  explicit InvertedPendulumPlant(double a = 1.0, double b = 0.2);

  std::string name() const override { return "inverted-pendulum"; }

  // Generic in the scalar type (double, and ExtendedReal for reference-mp).
  /// f: x1' = x2, x2' = a sin x1 - b x2 + u (see FixedSizePlant).
  template <class X, class U, class Xdot>
  void EvaluateDynamics(double /*t*/, const X& x, const U& u, Xdot& xdot) const {
    using std::sin;
    xdot[0] = x[1];
    xdot[1] = a_ * sin(x[0]) - b_ * x[1] + u[0];
  }
  /// f with df/dx = [[0, 1], [a cos x1, -b]] and df/du = [0; 1], from one sine and cosine.
  template <class X, class U, class Xdot, class DfDx, class DfDu>
  void EvaluateDynamicsAndJacobians(double /*t*/, const X& x, const U& u, Xdot& xdot,
                                    DfDx& dfdx, DfDu& dfdu) const {
    using std::cos;
    using std::sin;
    // sin and cos of the one angle side by side (the compiler forms one sincos call).
    const auto sine = sin(x[0]);
    const auto cosine = cos(x[0]);
    xdot[0] = x[1];
    xdot[1] = a_ * sine - b_ * x[1] + u[0];
    dfdx(0, 0) = 0.0;
    dfdx(0, 1) = 1.0;
    dfdx(1, 0) = a_ * cosine;
    dfdx(1, 1) = -b_;
    dfdu(0, 0) = 0.0;
    dfdu(1, 0) = 1.0;
  }
  /// h: y = x1, the angle.
  template <class X, class Y>
  void EvaluateOutput(const X& x, Y& y) const {
    y[0] = x[0];
  }
  /// dh/dx = [1, 0].
  template <class X, class DhDx>
  void EvaluateOutputJacobian(const X& /*x*/, DhDx& dhdx) const {
    dhdx(0, 0) = 1.0;
    dhdx(0, 1) = 0.0;
  }

  void Output(const VectorConstRef& x, VectorRef y) const override;
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const override;
  bool has_second_derivatives() const override { return true; }
  /// d2f (3 x 6, z = (x1, x2, u)): f_1 = x2 is linear, f_2 has the one nonzero entry
  /// d^2 f_2 / dx1^2 = -a sin x1 (column 3 + 0, row 0).
  void DynamicsSecondDerivatives(double t, const VectorConstRef& x, const VectorConstRef& u,
                                 MatrixRef d2f) const override;
  /// h = x1 is linear: d2h (2 x 2) is zero.
  void OutputSecondDerivatives(const VectorConstRef& x, MatrixRef d2h) const override;
  /// The model in cpp_bin_float_50 from the templates above (defined in
  /// src/systems/extended_precision_models.cc).
  std::shared_ptr<const ExtendedPrecisionModel> extended_precision_model() const override;

  /// a, the gravity coefficient of sin x1 (1 in the paper).
  double a() const { return a_; }
  /// b, the damping coefficient of x2 (0.2 in the paper).
  double b() const { return b_; }

 private:
  double a_;
  double b_;
};

}  // namespace lookahead
