#pragma once
/// @file
/// Second-order discrete sensitivities of the fixed-step lookahead schemes (`euler`, `rk4`):
/// x(t1) of the scheme from x(t0) = x0 with u held, its first derivatives S_x = dx(t1)/dx0,
/// S_u = dx(t1)/du, and its second derivatives in z = (x0, u), all exact for the scheme (the
/// derivative of the map the scheme computes, not of the ODE's flow).
///
/// How: write W = dxi/dz (n x m, m = n + k) and V = [W; 0 I] = d(xi, u)/dz (m x m). A scheme
/// step xi+ = xi + h sum_s b_s k_s with stages X_s = xi + h a_s k_(s-1), k_s = f(t_s, X_s, u)
/// is differentiated once (the first-order recursion the integrators run,
/// dk_s/dz = [f_x f_u](X_s) V_s) and once more:
///
///     d2k_s,i/dz2 = sum_c f_x(X_s)[i, c] d2X_s,c/dz2 + V_s^T Hf_i(X_s) V_s,
///
/// Hf_i the Hessian of f_i in (x, u) (Plant::DynamicsSecondDerivatives), and the stages and the
/// step combine the second derivatives with the same weights as the states. Euler is the one
/// stage k_1 = f(t_i, xi_i, u); RK4 the classical tableau (a = 0, 1/2, 1/2, 1;
/// b = 1/6, 1/3, 1/3, 1/6). The grid is FixedStepGrid's, so x(t1), S_x and S_u equal the
/// library's EulerIntegrator / RungeKutta4Integrator with the same settings (to rounding: the
/// sums are formed in another order).
///
/// Storage of the second derivatives: a matrix m x (n m) whose columns i m .. i m + m - 1 are
/// the symmetric Hessian of x_i(t1) in z: d2x(a, i m + b) = d^2 x_i(t1) / (dz_a dz_b), z_a the
/// a-th entry of x0 for a < n and u_(a - n) beyond. The same layout as Plant's d2f. With
/// `Eigen::Map<const Matrix>(d2x.data(), m * m, n)` column i is Hessian i flattened.
///
/// Cost per step and stage: one DynamicsAndJacobians, one DynamicsSecondDerivatives, and
/// O(n m^2 (n + m)) flops (the contraction with f_x and the n congruences V^T Hf_i V).
///
/// Requires Plant::has_second_derivatives() (ExpressionPlant, InvertedPendulumPlant,
/// LtiPlant); other plants, and every other integrator name, are refused by name.

#include <string>

#include "lookahead/core/types.h"
#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// The fixed-step schemes with second-order sensitivities.
enum class SecondOrderScheme {
  kEuler,  ///< forward Euler, the integrator name "euler"
  kRk4,    ///< classical RK4, the integrator name "rk4"
};

/// Parses an integrator name: "euler" or "rk4".
/// @throws std::invalid_argument naming the value for any other name (e.g. "odeint-rk4",
///   "cvodes-bdf": their second derivatives are not this recursion).
SecondOrderScheme ParseSecondOrderScheme(const std::string& name);

/// x(t1) of a fixed-step scheme and its first and second derivatives in z = (x0, u).
struct SecondOrderSensitivities {
  Vector x;      ///< x(t1), size n
  Matrix dx_dx0; ///< S_x = dx(t1)/dx0, n x n
  Matrix dx_du;  ///< S_u = dx(t1)/du, n x k
  /// d^2 x(t1) / dz^2, m x (n m), m = n + k: columns i m .. i m + m - 1 are the Hessian of
  /// x_i(t1) (see the file's description).
  Matrix d2x;
};

/// Runs the second-order sensitivity recursion of one scheme for one plant. The workspace is
/// sized at construction: Integrate allocates nothing once `out` has its sizes (it resizes
/// `out` on the first call). One object per thread (the workspace is its state); the plant may
/// be shared.
class SecondOrderSensitivityIntegrator {
 public:
  /// @param plant must outlive the integrator.
  /// @param scheme euler or rk4.
  /// @throws std::invalid_argument naming the plant when it has no second derivatives.
  SecondOrderSensitivityIntegrator(const Plant& plant, SecondOrderScheme scheme);

  /// The scheme from t0 to t1 on FixedStepGrid(t0, t1, settings), u held, x(t0) = x0.
  /// @throws std::invalid_argument naming t0/t1 (not finite, t1 <= t0), x0 or u (wrong size,
  ///   not finite), or the settings (as ValidateFixedStepSettings).
  void Integrate(double t0, double t1, const FixedStepSettings& settings,
                 const VectorConstRef& x0, const VectorConstRef& u,
                 SecondOrderSensitivities& out);

  /// The same with `steps` steps of (t1 - t0) / steps (steps >= 1).
  void Integrate(double t0, double t1, int steps, const VectorConstRef& x0,
                 const VectorConstRef& u, SecondOrderSensitivities& out);

  /// The scheme integrated.
  SecondOrderScheme scheme() const { return scheme_; }

 private:
  // One stage: k = f(t, X, u), K = dk/dz, L = d2k/dz2 from X, D = dX/dz, E = d2X/dz2.
  void Stage(double t, const VectorConstRef& u);

  const Plant& plant_;
  SecondOrderScheme scheme_;
  int n_;
  int k_;
  int m_;
  // The stage argument (X, D, E), its slopes (k, K, L) and the step's sums of slopes.
  Matrix W_;  // dxi/dz = [S_x S_u] of the current step
  Vector X_, slope_, slope_sum_;
  Matrix D_, K_, K_sum_;
  Matrix E_, L_, L_sum_;
  Matrix V_, J_, H_, HV_;  // [D; 0 I], [f_x f_u], Hessians of f, Hf_i V
};

/// One call of SecondOrderSensitivityIntegrator (allocates its workspace and result).
/// @param plant a plant with second derivatives.
/// @param scheme "euler" or "rk4".
/// @param t0 the interval's start.
/// @param t1 its end, > t0.
/// @param steps the number of equal steps, >= 1.
/// @param x0 x(t0), size n.
/// @param u the held input, size k.
/// @throws std::invalid_argument as ParseSecondOrderScheme and the integrator.
SecondOrderSensitivities ComputeSecondOrderSensitivities(const Plant& plant,
                                                         const std::string& scheme, double t0,
                                                         double t1, int steps,
                                                         const VectorConstRef& x0,
                                                         const VectorConstRef& u);

}  // namespace lookahead
