#pragma once
/// @file
/// Linear time-invariant plant with a constant offset: x' = A x + B u + d, y = C x (paper Eq. 16;
/// the offset d carries the ramp term of the position example, Eq. 26).

#include <string>

#include "lookahead/systems/plant.h"

namespace lookahead {

/// x' = A x + B u + d, y = C x. A is n x n, B n x k, C p x n, d size n (zero by default).
class LtiPlant : public Plant {
 public:
  /// @throws std::invalid_argument on inconsistent shapes or non-finite entries.
  LtiPlant(Matrix A, Matrix B, Matrix C, std::string name = "lti");
  /// @throws std::invalid_argument on inconsistent shapes or non-finite entries.
  LtiPlant(Matrix A, Matrix B, Matrix C, Vector d, std::string name);

  std::string name() const override { return name_; }
  int state_dimension() const override { return static_cast<int>(A_.rows()); }
  int input_dimension() const override { return static_cast<int>(B_.cols()); }
  int output_dimension() const override { return static_cast<int>(C_.rows()); }

  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override;
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override;
  void DynamicsAndJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                            VectorRef xdot, MatrixRef dfdx, MatrixRef dfdu) const override;
  void Output(const VectorConstRef& x, VectorRef y) const override;
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const override;
  bool has_second_derivatives() const override { return true; }
  /// f is affine in (x, u): d2f (m x (n m)) is zero.
  void DynamicsSecondDerivatives(double t, const VectorConstRef& x, const VectorConstRef& u,
                                 MatrixRef d2f) const override;
  /// h = C x is linear: d2h (n x (p n)) is zero.
  void OutputSecondDerivatives(const VectorConstRef& x, MatrixRef d2h) const override;
  /// The same plant in cpp_bin_float_50 (A, B, C, d converted exactly; defined in
  /// src/systems/extended_precision_models.cc).
  std::shared_ptr<const ExtendedPrecisionModel> extended_precision_model() const override;

  /// A, n x n.
  const Matrix& A() const { return A_; }
  /// B, n x k.
  const Matrix& B() const { return B_; }
  /// C, p x n.
  const Matrix& C() const { return C_; }
  /// d, size n (zero unless given).
  const Vector& d() const { return d_; }

 private:
  Matrix A_;
  Matrix B_;
  Matrix C_;
  Vector d_;
  std::string name_;
};

/// Position control with drag in the paper's ramp coordinates (Eq. 26):
/// x1' = x2 - r, x2' = a x2 + u, y = x1 = position - r t. r = ramp_slope (0: untransformed
/// plant y' = v, v' = a v + u with y = position).
/// @throws std::invalid_argument when a or ramp_slope is not finite.
LtiPlant MakePositionWithDrag(double a, double ramp_slope = 0.0);

/// Single integrator p' = u, y = p in R^dimension (the platoon's point-ahead model, Eq. 33).
/// @throws std::invalid_argument when dimension < 1.
LtiPlant MakeSingleIntegrator(int dimension);

/// A seeded random stable LTI plant: A = Q D Q^T (Q orthogonal, D real block-diagonal, so A is
/// normal) with eigenvalues' real parts in
/// [-3, -0.5], B and C with standard normal entries. Used as the "random 4-state, 2-input" case.
/// Drawn from std::mt19937(seed) in this order, the same with every compiler: D's 2 x 2 blocks
/// (decay in [0.5, 3], then rotation, each block), the last 1 x 1 block when n is odd, the n x n
/// normal matrix whose QR gives Q, then C, then B (matrices column by column).
/// @throws std::invalid_argument when n < 1 or k < 1 or k > n.
LtiPlant MakeRandomStableLti(int n, int k, unsigned seed);

}  // namespace lookahead
