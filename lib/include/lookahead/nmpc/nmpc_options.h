#pragma once
/// @file
/// Settings of the tracking NMPC (NmpcController): horizon, weights, box, IPOPT's tolerance,
/// iteration limit and time budget.

#include <limits>
#include <string>
#include <vector>

#include "lookahead/core/types.h"

namespace lookahead {

/// The NMPC's optimal control problem over N = horizon_steps sample periods h, solved by IPOPT
/// at every sample from the measured x(t_0) and the input held before it, u_{-1}:
///
///   min  sum_{i=1}^{N} w_i ||h(x_i) - r(t_i)||^2_Q + sum_{i=0}^{N-1} ||u_i - u_{i-1}||^2_R
///   s.t. x_0 = x(t_0),  x_{i+1} = Phi(x_i, u_i)  (the lookahead integrator over [t_i, t_i + h]),
///        lower <= u_i <= upper,
///
/// with t_i = t_0 + i h, w_i = 1 for i < N and w_N = terminal_weight,
/// Q = diag(output_weight), R = diag(input_change_weight).
struct NmpcOptions {
  int horizon_steps = 10;  ///< N >= 1
  /// diag(Q), size p (the plant's output dimension), entries finite and >= 0; empty: all 1.
  Vector output_weight;
  /// diag(R), size k (the input dimension), entries finite and >= 0; empty: all 0.01.
  Vector input_change_weight;
  double terminal_weight = 1.0;  ///< w_N, finite and >= 0
  /// The input box, lower_i <= u_i <= upper_i: its lower bounds, size k, each a number or
  /// -inf; empty: no box (input_upper empty too).
  Vector input_lower;
  /// The box's upper bounds, size k, each a number or +inf and > input_lower_i; empty exactly
  /// when input_lower is.
  Vector input_upper;
  double tolerance = 1e-8;  ///< IPOPT's tol, finite and > 0
  int max_iterations = 100;  ///< IPOPT's max_iter, >= 1 (1..3 warm-started: RTI-like)
  /// CPU seconds per solve (IPOPT's max_cpu_time), > 0; infinity (the default): no budget.
  double time_budget = std::numeric_limits<double>::infinity();
  /// A solve stopped by max_iterations applies its last iterate (counted as iteration-limited)
  /// instead of failing: the RTI-like setting of max_iterations = 1..3 warm-started. Off: such
  /// a solve is a failure, and the loop holds the previous input.
  bool accept_iteration_limit = false;
  /// "limited-memory" (IPOPT's L-BFGS, any plant), "gauss-newton": the cost's Gauss-Newton
  /// Hessian 2 w_i dh/dx^T Q dh/dx (+ the R terms), with no curvature of Phi or h; exact for an
  /// LTI plant (affine Phi, linear h), where IPOPT then takes Newton steps on a QP; or "exact":
  /// the Lagrangian's Hessian, the cost's with the curvature of h plus sum_i lambda_i^T
  /// d2Phi_i/dz_i^2 from the interval integrator's second-order sensitivities (needs
  /// Plant::has_second_derivatives() and an "euler" or "rk4" interval integrator;
  /// MultipleShootingProblem refuses others by name).
  std::string hessian = "limited-memory";
  bool warm_start = true;  ///< start from the previous solution shifted by one interval
};

/// The valid values of NmpcOptions::hessian.
const std::vector<std::string>& NmpcHessianNames();

/// @throws std::invalid_argument naming the field and its value ("Invalid NmpcOptions:
///   horizon_steps = 0; must be >= 1"), also for weights or box of a size other than
///   output_dimension / input_dimension, a box with lower_i >= upper_i, an unknown hessian.
void ValidateNmpcOptions(const NmpcOptions& options, int input_dimension, int output_dimension);

}  // namespace lookahead
