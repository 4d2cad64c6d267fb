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
  /// @param interval_integrator a fixed-step scheme (euler, rk4, odeint-rk4); its step_size or
  ///   step_count applies to each interval of length sample_period.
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

  int state_dimension() const { return n_; }
  int input_dimension() const { return k_; }
  int horizon_steps() const { return horizon_; }
  double sample_period() const { return sample_period_; }
  double t0() const { return t0_; }
  Eigen::Index variable_count() const;
  Eigen::Index constraint_count() const;
  Eigen::Index state_offset(int i) const { return static_cast<Eigen::Index>(i) * (n_ + k_); }
  Eigen::Index input_offset(int i) const { return state_offset(i) + n_; }

  /// Bounds on w: the box on each u_i (+-inf where none), +-inf on the states.
  void VariableBounds(VectorRef lower, VectorRef upper) const;
  /// A starting point: x_i = x(t_0), u_i = u_{-1} clipped into the box.
  void InitialGuess(VectorRef w) const;

  double Cost(const VectorConstRef& w);
  void CostGradient(const VectorConstRef& w, VectorRef gradient);
  void Constraints(const VectorConstRef& w, VectorRef c);

  std::size_t jacobian_nonzeros() const { return jacobian_rows_.size(); }
  const std::vector<int>& jacobian_rows() const { return jacobian_rows_; }
  const std::vector<int>& jacobian_columns() const { return jacobian_columns_; }
  void JacobianValues(const VectorConstRef& w, VectorRef values);
  /// The Jacobian dc/dw as a dense matrix (for tests and small problems).
  Matrix DenseJacobian(const VectorConstRef& w);

  /// The Gauss-Newton Hessian of the cost, times objective_factor (NmpcOptions::hessian).
  std::size_t hessian_nonzeros() const { return hessian_rows_.size(); }
  const std::vector<int>& hessian_rows() const { return hessian_rows_; }
  const std::vector<int>& hessian_columns() const { return hessian_columns_; }
  void HessianValues(const VectorConstRef& w, double objective_factor, VectorRef values);

 private:
  void Propagate(const VectorConstRef& w);
  void BuildStructure();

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
};

}  // namespace lookahead
