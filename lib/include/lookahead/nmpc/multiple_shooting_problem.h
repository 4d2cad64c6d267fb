#pragma once
/// @file
/// The NMPC's nonlinear program by multiple shooting: cost, constraints, their exact
/// derivatives and sparsity, with no solver in sight (NmpcController hands it to IPOPT).

#include <memory>
#include <vector>

#include "lookahead/control/reference.h"
#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/nmpc/nmpc_options.h"
#include "lookahead/prediction/second_order_sensitivities.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// The problem of NmpcOptions over N intervals of length h. Variables
/// w = (x_0, u_0, x_1, u_1, ..., x_{N-1}, u_{N-1}, x_N), N (n + k) + n of them; constraints
/// c = (x_0 - x(t_0), Phi_0(x_0, u_0) - x_1, ..., Phi_{N-1}(x_{N-1}, u_{N-1}) - x_N) = 0,
/// n (N + 1) of them, where Phi_i advances the plant over [t_i, t_i + h] with u_i held by the
/// fixed-step interval integrator. Its Jacobian blocks are the integrator's exact discrete
/// sensitivities S_x = dPhi/dx, S_u = dPhi/du, so the NLP's derivatives are those of the
/// discretisation it solves. Sparse matrices are (row, column, value) triplets in the order of
/// the structure functions; the Hessian is its lower triangle.
///
/// Holds references to plant and reference: both must outlive it. Not thread-safe (scratch).
class MultipleShootingProblem {
 public:
  /// The problem on plant and reference; its stage starts at t_0 = 0 with a zero measured state
  /// and previous input (call SetStage before solving).
  /// @param plant the model Phi_i advances and h evaluates (n states, k inputs, p outputs);
  ///   referenced, not copied: it must outlive the problem.
  /// @param reference r, of dimension p, sampled at t_0 + i sample_period (i = 0..N) by
  ///   SetStage; referenced, not copied: it must outlive the problem.
  /// @param interval_integrator a fixed-step scheme (euler, rk4, odeint-rk4); its step_size or
  ///   step_count applies to each interval of length sample_period.
  /// @param sample_period h, s, finite and > 0: the length of every shooting interval.
  /// @param options horizon N, weights, box (NmpcOptions; copied). Empty output_weight and
  ///   input_change_weight become all 1 and all 0.01.
  /// @throws std::invalid_argument naming the field: an adaptive or unknown integrator,
  ///   sample_period not finite and > 0, options as ValidateNmpcOptions, a reference whose
  ///   dimension is not the plant's output dimension.
  MultipleShootingProblem(const Plant& plant, const Reference& reference,
                          const IntegratorConfig& interval_integrator, double sample_period,
                          const NmpcOptions& options);
  ~MultipleShootingProblem();
  MultipleShootingProblem(const MultipleShootingProblem&) = delete;
  MultipleShootingProblem& operator=(const MultipleShootingProblem&) = delete;

  /// Sets t_0, the measured state x(t_0) and the input held before, u_{-1}.
  /// @throws std::invalid_argument on sizes other than n, k or non-finite entries.
  void SetStage(double t0, const VectorConstRef& measured_state,
                const VectorConstRef& previous_input);

  /// n, the plant's state dimension.
  int state_dimension() const { return n_; }
  /// k, the plant's input dimension.
  int input_dimension() const { return k_; }
  /// N, the number of shooting intervals (NmpcOptions::horizon_steps), >= 1.
  int horizon_steps() const { return horizon_; }
  /// h, the length of each interval, s (> 0).
  double sample_period() const { return sample_period_; }
  /// t_0, the start of the stage set last (SetStage; 0 before the first call).
  double t0() const { return t0_; }
  /// The size of w: N (n + k) + n.
  Eigen::Index variable_count() const;
  /// The number of equality constraints c(w) = 0: n (N + 1).
  Eigen::Index constraint_count() const;
  /// The index of x_i's first entry in w, i (n + k); not range-checked.
  /// @param i the node, 0 <= i <= N.
  Eigen::Index state_offset(int i) const { return static_cast<Eigen::Index>(i) * (n_ + k_); }
  /// The index of u_i's first entry in w, i (n + k) + n; not range-checked.
  /// @param i the interval, 0 <= i < N.
  Eigen::Index input_offset(int i) const { return state_offset(i) + n_; }

  /// Bounds on w: the box on each u_i (+-inf where none), +-inf on the states.
  void VariableBounds(VectorRef lower, VectorRef upper) const;
  /// A starting point: x_i = x(t_0), u_i = u_{-1} clipped into the box.
  void InitialGuess(VectorRef w) const;

  /// The cost of NmpcOptions at w: sum_{i=1}^{N} w_i ||h(x_i) - r(t_i)||^2_Q +
  /// sum_{i=0}^{N-1} ||u_i - u_{i-1}||^2_R, with u_{-1} the stage's previous input. Evaluates
  /// h only: no interval is integrated. Sizes are not checked.
  /// @param w the variables, size variable_count().
  double Cost(const VectorConstRef& w);
  /// The cost's gradient at w: 2 w_i (dh/dx)^T Q (h(x_i) - r(t_i)) on each x_i (i >= 1, zero on
  /// x_0) and 2 R (d_i - d_{i+1}) on each u_i, d_i = u_i - u_{i-1} (d_N = 0). No integration.
  /// @param w the variables, size variable_count().
  /// @param gradient overwritten, size variable_count().
  void CostGradient(const VectorConstRef& w, VectorRef gradient);
  /// The constraints at w: (x_0 - x(t_0), Phi_0(x_0, u_0) - x_1, ..., Phi_{N-1} - x_N).
  /// Integrates every interval with its sensitivities, unless w is the point propagated last
  /// (the cache JacobianValues shares: Constraints then JacobianValues at one w integrates once).
  /// @param w the variables, size variable_count().
  /// @param c overwritten, size constraint_count().
  /// @throws std::invalid_argument or SolverError (NON_FINITE_STATE) from the interval
  ///   integrator, e.g. on a non-finite x_i or u_i or a state that leaves the floating-point
  ///   range (NmpcController turns these into a failed evaluation for IPOPT).
  void Constraints(const VectorConstRef& w, VectorRef c);

  /// The number of entries of the sparse Jacobian dc/dw: n + N n (n + k + 1).
  std::size_t jacobian_nonzeros() const { return jacobian_rows_.size(); }
  /// The row (constraint index) of each Jacobian entry, fixed at construction: first the n of
  /// the identity on x_0, then for each interval i and each row of Phi_i - x_{i+1} the n entries
  /// of S_x on x_i, the k of S_u on u_i and the -1 on x_{i+1}.
  const std::vector<int>& jacobian_rows() const { return jacobian_rows_; }
  /// The column (index in w) of each Jacobian entry, in the order of jacobian_rows().
  const std::vector<int>& jacobian_columns() const { return jacobian_columns_; }
  /// The Jacobian's entries at w, in the order of jacobian_rows(): 1 on x_0, then S_x =
  /// dPhi_i/dx_i, S_u = dPhi_i/du_i and -1 row by row. Propagates as Constraints (same cache).
  /// @param w the variables, size variable_count().
  /// @param values overwritten, size jacobian_nonzeros().
  /// @throws as Constraints.
  void JacobianValues(const VectorConstRef& w, VectorRef values);
  /// The Jacobian dc/dw as a dense matrix (for tests and small problems).
  Matrix DenseJacobian(const VectorConstRef& w);

  /// The Gauss-Newton Hessian of the cost, times objective_factor (NmpcOptions::hessian): the
  /// number of entries of its lower triangle, N n (n + 1) / 2 + (2 N - 1) k.
  std::size_t hessian_nonzeros() const { return hessian_rows_.size(); }
  /// The row (index in w) of each Hessian entry, fixed at construction: for each x_i (i >= 1)
  /// its n x n block's lower triangle row by row, then for each u_i its diagonal, each entry
  /// followed (i < N - 1) by its coupling with u_{i+1}, which lies below the diagonal.
  const std::vector<int>& hessian_rows() const { return hessian_rows_; }
  /// The column (index in w) of each Hessian entry, in the order of hessian_rows().
  const std::vector<int>& hessian_columns() const { return hessian_columns_; }
  /// The Hessian's entries at w, in the order of hessian_rows(), all times objective_factor:
  /// 2 w_i (dh/dx)^T Q dh/dx on x_i, 2 R on u_i's diagonal (4 R for i < N - 1, which is in two
  /// input changes), -2 R between u_{i+1} and u_i. The constraints' curvature is left out
  /// (Gauss-Newton), so no multipliers are read; no interval is integrated.
  /// @param w the variables, size variable_count().
  /// @param objective_factor the factor on the cost's Hessian (IPOPT's obj_factor).
  /// @param values overwritten, size hessian_nonzeros().
  void HessianValues(const VectorConstRef& w, double objective_factor, VectorRef values);

  /// The exact Hessian of the Lagrangian (NmpcOptions::hessian = "exact"): the number of
  /// entries of its lower triangle, N m (m + 1) / 2 + n (n + 1) / 2 + (N - 1) k, m = n + k;
  /// 0 under the other settings.
  std::size_t lagrangian_hessian_nonzeros() const { return lagrangian_rows_.size(); }
  /// The row (index in w) of each entry of the Lagrangian's Hessian, fixed at construction:
  /// for each interval i the lower triangle, row by row, of the (n + k) x (n + k) block of
  /// z_i = (x_i, u_i) (contiguous in w), then that of the n x n block of x_N, then the
  /// coupling of u_{i+1} with u_i (i < N - 1), one entry per input. Empty unless "exact".
  const std::vector<int>& lagrangian_hessian_rows() const { return lagrangian_rows_; }
  /// The column (index in w) of each entry, in the order of lagrangian_hessian_rows().
  const std::vector<int>& lagrangian_hessian_columns() const { return lagrangian_columns_; }
  /// The Hessian of L(w) = objective_factor Cost(w) + multipliers^T Constraints(w), in the
  /// order of lagrangian_hessian_rows(): on z_i, sum_r lambda_{(i+1) n + r} d2Phi_{i,r}/dz_i^2
  /// (the interval integrator's second-order sensitivities, exact for the scheme) plus, on
  /// x_i (i >= 1), objective_factor 2 w_i (dh/dx^T Q dh/dx + sum_j Q_j e_j d2h_j/dx2),
  /// e = h(x_i) - r(t_i), and on u_i the R terms of HessianValues. The rows of x_0 - x(t_0)
  /// are linear: their multipliers are not read. Integrates every interval once (allocates
  /// nothing).
  /// @param w the variables, size variable_count().
  /// @param objective_factor the factor on the cost's Hessian (IPOPT's obj_factor).
  /// @param multipliers lambda, one per constraint, size constraint_count().
  /// @param values overwritten, size lagrangian_hessian_nonzeros().
  /// @throws std::invalid_argument naming hessian unless NmpcOptions::hessian is "exact"; as
  ///   Constraints from the integrator.
  void LagrangianHessianValues(const VectorConstRef& w, double objective_factor,
                               const VectorConstRef& multipliers, VectorRef values);
  /// The Lagrangian's Hessian as a dense symmetric matrix (for tests and small problems).
  /// @param w the variables, size variable_count().
  /// @param objective_factor the factor on the cost's Hessian.
  /// @param multipliers lambda, size constraint_count().
  /// @throws as LagrangianHessianValues.
  Matrix DenseLagrangianHessian(const VectorConstRef& w, double objective_factor,
                                const VectorConstRef& multipliers);

 private:
  void Propagate(const VectorConstRef& w);
  void BuildStructure();
  void BuildLagrangianStructure();
  void AddOutputCostHessian(const VectorConstRef& x, const VectorConstRef& reference,
                            double factor, MatrixRef block);

  const Plant& plant_;
  const Reference& reference_;
  std::unique_ptr<Integrator> integrator_;
  NmpcOptions options_;
  int n_;
  int k_;
  int p_;
  int horizon_;
  double sample_period_;
  double t0_ = 0.0;
  Vector measured_state_;
  Vector previous_input_;
  Vector output_weight_;        // diag(Q)
  Vector input_change_weight_;  // diag(R)
  Matrix references_;           // p x (N + 1): r(t_i)
  std::vector<int> jacobian_rows_, jacobian_columns_;
  std::vector<int> hessian_rows_, hessian_columns_;
  // Cache of the last propagated point: Phi_i and its sensitivities.
  bool propagated_ = false;
  Vector propagated_point_;
  Matrix phi_;                  // n x N
  std::vector<Matrix> s_x_, s_u_;
  Vector output_, state_scratch_;
  Matrix output_jacobian_;
  // The exact Hessian ("exact" only): the second-order recursion of the interval integrator,
  // its grid per interval, its result, a stage block and h's Hessians.
  std::unique_ptr<SecondOrderSensitivityIntegrator> second_order_;
  FixedStepSettings second_order_grid_;
  SecondOrderSensitivities second_order_result_;
  Matrix stage_block_;
  Matrix output_hessians_;
  Matrix weighted_output_jacobian_;  // Q dh/dx
  std::vector<int> lagrangian_rows_, lagrangian_columns_;
};

}  // namespace lookahead
