#include "lookahead/nmpc/multiple_shooting_problem.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lookahead/core/validation.h"
#include "lookahead/simulation/interval_integrators.h"

namespace lookahead {
namespace {

constexpr const char* kShootingContext = "MultipleShootingProblem";
constexpr double kDefaultInputChangeWeight = 0.01;

std::unique_ptr<Integrator> MakeShootingIntegrator(const IntegratorConfig& config,
                                                   double sample_period) {
  if (!IsFixedStepIntegratorName(config.name)) {
    ThrowInvalidArgument(kShootingContext, "interval_integrator.name", "\"" + config.name + "\"",
                         "a fixed-step scheme (euler, rk4, odeint-rk4): the NLP's Jacobian is "
                         "its exact discrete sensitivity");
  }
  RequirePositive(kShootingContext, "sample_period", sample_period);
  return MakeIntervalIntegrator(config, sample_period);
}

}  // namespace

MultipleShootingProblem::MultipleShootingProblem(const Plant& plant, const Reference& reference,
                                                 const IntegratorConfig& interval_integrator,
                                                 double sample_period,
                                                 const NmpcOptions& options)
    : plant_(plant),
      reference_(reference),
      integrator_(MakeShootingIntegrator(interval_integrator, sample_period)),
      options_(options),
      n_(plant.state_dimension()),
      k_(plant.input_dimension()),
      p_(plant.output_dimension()),
      horizon_(options.horizon_steps),
      sample_period_(sample_period) {
  ValidateNmpcOptions(options, k_, p_);
  RequireDimension(kShootingContext, "reference dimension", reference.dimension(), p_);
  output_weight_ = options.output_weight.size() > 0 ? options.output_weight
                                                    : Vector(Vector::Ones(p_));
  input_change_weight_ = options.input_change_weight.size() > 0
                             ? options.input_change_weight
                             : Vector(Vector::Constant(k_, kDefaultInputChangeWeight));
  measured_state_ = Vector::Zero(n_);
  previous_input_ = Vector::Zero(k_);
  references_.resize(p_, horizon_ + 1);
  phi_.resize(n_, horizon_);
  s_x_.assign(static_cast<std::size_t>(horizon_), Matrix(n_, n_));
  s_u_.assign(static_cast<std::size_t>(horizon_), Matrix(n_, k_));
  output_.resize(p_);
  state_scratch_.resize(n_);
  output_jacobian_.resize(p_, n_);
  BuildStructure();
  if (options.hessian == "exact") {
    if (!plant.has_second_derivatives()) {
      ThrowInvalidArgument(kShootingContext, "hessian", "\"exact\"",
                           "a plant with second derivatives (Plant::has_second_derivatives); "
                           "plant \"" + plant.name() + "\" has none");
    }
    if (interval_integrator.name != "euler" && interval_integrator.name != "rk4") {
      ThrowInvalidArgument(kShootingContext, "interval_integrator.name",
                           "\"" + interval_integrator.name + "\"",
                           "euler or rk4 with hessian = \"exact\" (the schemes with "
                           "second-order sensitivities)");
    }
    const IntegratorConfig per_interval =
        IntervalIntegratorConfig(interval_integrator, sample_period);
    second_order_grid_ = FixedStepSettings{per_interval.step_size, per_interval.step_count};
    second_order_ = std::make_unique<SecondOrderSensitivityIntegrator>(
        plant, ParseSecondOrderScheme(interval_integrator.name));
    stage_block_.resize(n_ + k_, n_ + k_);
    output_hessians_.resize(n_, static_cast<Eigen::Index>(p_) * n_);
    weighted_output_jacobian_.resize(p_, n_);
    BuildLagrangianStructure();
  }
  SetStage(0.0, measured_state_, previous_input_);
}

MultipleShootingProblem::~MultipleShootingProblem() = default;

Eigen::Index MultipleShootingProblem::variable_count() const {
  return static_cast<Eigen::Index>(horizon_) * (n_ + k_) + n_;
}

Eigen::Index MultipleShootingProblem::constraint_count() const {
  return static_cast<Eigen::Index>(horizon_ + 1) * n_;
}

void MultipleShootingProblem::SetStage(double t0, const VectorConstRef& measured_state,
                                       const VectorConstRef& previous_input) {
  RequireFinite(kShootingContext, "t0", t0);
  RequireDimension(kShootingContext, "measured_state", measured_state.size(), n_);
  RequireDimension(kShootingContext, "previous_input", previous_input.size(), k_);
  RequireFinite(kShootingContext, "measured_state", measured_state);
  RequireFinite(kShootingContext, "previous_input", previous_input);
  t0_ = t0;
  measured_state_ = measured_state;
  previous_input_ = previous_input;
  for (int i = 0; i <= horizon_; ++i) {
    reference_.Value(t0 + i * sample_period_, references_.col(i));
  }
}

void MultipleShootingProblem::VariableBounds(VectorRef lower, VectorRef upper) const {
  lower.setConstant(-INFINITY);
  upper.setConstant(INFINITY);
  if (options_.input_lower.size() == 0) return;
  for (int i = 0; i < horizon_; ++i) {
    lower.segment(input_offset(i), k_) = options_.input_lower;
    upper.segment(input_offset(i), k_) = options_.input_upper;
  }
}

void MultipleShootingProblem::InitialGuess(VectorRef w) const {
  Vector input = previous_input_;
  if (options_.input_lower.size() > 0) {
    input = input.cwiseMax(options_.input_lower).cwiseMin(options_.input_upper);
  }
  for (int i = 0; i <= horizon_; ++i) {
    w.segment(state_offset(i), n_) = measured_state_;
    if (i < horizon_) w.segment(input_offset(i), k_) = input;
  }
}

// J = sum_{i=1}^{N} w_i ||h(x_i) - r_i||^2_Q + sum_{i=0}^{N-1} ||u_i - u_{i-1}||^2_R.
double MultipleShootingProblem::Cost(const VectorConstRef& w) {
  double cost = 0.0;
  for (int i = 1; i <= horizon_; ++i) {
    plant_.Output(w.segment(state_offset(i), n_), output_);
    output_ -= references_.col(i);
    const double weight = i == horizon_ ? options_.terminal_weight : 1.0;
    cost += weight * output_.cwiseAbs2().dot(output_weight_);
  }
  for (int i = 0; i < horizon_; ++i) {
    const auto before = i == 0 ? VectorConstRef(previous_input_)
                               : VectorConstRef(w.segment(input_offset(i - 1), k_));
    cost += (w.segment(input_offset(i), k_) - before).cwiseAbs2().dot(input_change_weight_);
  }
  return cost;
}

// dJ/dx_i = 2 w_i (dh/dx)^T Q e_i; dJ/du_i = 2 R (d_i - d_{i+1}), d_i = u_i - u_{i-1}.
void MultipleShootingProblem::CostGradient(const VectorConstRef& w, VectorRef gradient) {
  gradient.setZero();
  for (int i = 1; i <= horizon_; ++i) {
    const auto x = w.segment(state_offset(i), n_);
    plant_.Output(x, output_);
    output_ -= references_.col(i);
    plant_.OutputJacobian(x, output_jacobian_);
    const double weight = i == horizon_ ? options_.terminal_weight : 1.0;
    gradient.segment(state_offset(i), n_) =
        2.0 * weight * output_jacobian_.transpose() * output_weight_.cwiseProduct(output_);
  }
  for (int i = 0; i < horizon_; ++i) {
    const auto before = i == 0 ? VectorConstRef(previous_input_)
                               : VectorConstRef(w.segment(input_offset(i - 1), k_));
    const Vector change = 2.0 * input_change_weight_.cwiseProduct(
                                    w.segment(input_offset(i), k_) - before);
    gradient.segment(input_offset(i), k_) += change;
    if (i > 0) gradient.segment(input_offset(i - 1), k_) -= change;
  }
}

// Phi_i and S_x, S_u of every interval at w, unless w is the point last propagated.
void MultipleShootingProblem::Propagate(const VectorConstRef& w) {
  if (propagated_ && w == propagated_point_) return;
  propagated_ = false;
  for (int i = 0; i < horizon_; ++i) {
    const double t = t0_ + i * sample_period_;
    state_scratch_ = w.segment(state_offset(i), n_);
    integrator_->AdvanceWithSensitivities(plant_, t, t + sample_period_,
                                          w.segment(input_offset(i), k_), state_scratch_,
                                          s_x_[static_cast<std::size_t>(i)],
                                          s_u_[static_cast<std::size_t>(i)]);
    phi_.col(i) = state_scratch_;
  }
  propagated_point_ = w;
  propagated_ = true;
}

void MultipleShootingProblem::Constraints(const VectorConstRef& w, VectorRef c) {
  Propagate(w);
  c.head(n_) = w.head(n_) - measured_state_;
  for (int i = 0; i < horizon_; ++i) {
    c.segment(static_cast<Eigen::Index>(i + 1) * n_, n_) =
        phi_.col(i) - w.segment(state_offset(i + 1), n_);
  }
}

// Row blocks: x_0 - x(t_0) (identity on x_0); Phi_i - x_{i+1} (S_x on x_i, S_u on u_i, -I on
// x_{i+1}), each row's entries in that order.
void MultipleShootingProblem::BuildStructure() {
  auto add = [](std::vector<int>& rows, std::vector<int>& columns, Eigen::Index row,
                Eigen::Index column) {
    rows.push_back(static_cast<int>(row));
    columns.push_back(static_cast<int>(column));
  };
  for (int r = 0; r < n_; ++r) add(jacobian_rows_, jacobian_columns_, r, r);
  for (int i = 0; i < horizon_; ++i) {
    for (int r = 0; r < n_; ++r) {
      const Eigen::Index row = static_cast<Eigen::Index>(i + 1) * n_ + r;
      for (int c = 0; c < n_; ++c) add(jacobian_rows_, jacobian_columns_, row, state_offset(i) + c);
      for (int c = 0; c < k_; ++c) add(jacobian_rows_, jacobian_columns_, row, input_offset(i) + c);
      add(jacobian_rows_, jacobian_columns_, row, state_offset(i + 1) + r);
    }
  }
  // Lower triangle: the x_i blocks (i >= 1), then the diagonal of each u_i block and the
  // coupling of u_{i+1} with u_i (R diagonal).
  for (int i = 1; i <= horizon_; ++i) {
    for (int r = 0; r < n_; ++r) {
      for (int c = 0; c <= r; ++c) {
        add(hessian_rows_, hessian_columns_, state_offset(i) + r, state_offset(i) + c);
      }
    }
  }
  for (int i = 0; i < horizon_; ++i) {
    for (int j = 0; j < k_; ++j) {
      add(hessian_rows_, hessian_columns_, input_offset(i) + j, input_offset(i) + j);
      if (i + 1 < horizon_) {
        add(hessian_rows_, hessian_columns_, input_offset(i + 1) + j, input_offset(i) + j);
      }
    }
  }
}

void MultipleShootingProblem::JacobianValues(const VectorConstRef& w, VectorRef values) {
  Propagate(w);
  Eigen::Index next = 0;
  for (int r = 0; r < n_; ++r) values(next++) = 1.0;
  for (int i = 0; i < horizon_; ++i) {
    const Matrix& s_x = s_x_[static_cast<std::size_t>(i)];
    const Matrix& s_u = s_u_[static_cast<std::size_t>(i)];
    for (int r = 0; r < n_; ++r) {
      for (int c = 0; c < n_; ++c) values(next++) = s_x(r, c);
      for (int c = 0; c < k_; ++c) values(next++) = s_u(r, c);
      values(next++) = -1.0;
    }
  }
}

Matrix MultipleShootingProblem::DenseJacobian(const VectorConstRef& w) {
  Vector values(static_cast<Eigen::Index>(jacobian_nonzeros()));
  JacobianValues(w, values);
  Matrix jacobian = Matrix::Zero(constraint_count(), variable_count());
  for (std::size_t e = 0; e < jacobian_nonzeros(); ++e) {
    jacobian(jacobian_rows_[e], jacobian_columns_[e]) += values(static_cast<Eigen::Index>(e));
  }
  return jacobian;
}

// x_i: 2 w_i (dh/dx)^T Q dh/dx; u_i: 2 R (twice for i < N - 1: d_i and d_{i+1}); u_{i+1}, u_i:
// -2 R. Its order is BuildStructure's.
void MultipleShootingProblem::HessianValues(const VectorConstRef& w, double objective_factor,
                                            VectorRef values) {
  Eigen::Index next = 0;
  for (int i = 1; i <= horizon_; ++i) {
    plant_.OutputJacobian(w.segment(state_offset(i), n_), output_jacobian_);
    const double weight = i == horizon_ ? options_.terminal_weight : 1.0;
    const Matrix block = 2.0 * objective_factor * weight * output_jacobian_.transpose() *
                         output_weight_.asDiagonal() * output_jacobian_;
    for (int r = 0; r < n_; ++r) {
      for (int c = 0; c <= r; ++c) values(next++) = block(r, c);
    }
  }
  for (int i = 0; i < horizon_; ++i) {
    for (int j = 0; j < k_; ++j) {
      const double r = 2.0 * objective_factor * input_change_weight_(j);
      values(next++) = i + 1 < horizon_ ? 2.0 * r : r;
      if (i + 1 < horizon_) values(next++) = -r;
    }
  }
}

// Lower triangles of the stage blocks z_i = (x_i, u_i), of x_N, then the u_{i+1}, u_i coupling.
void MultipleShootingProblem::BuildLagrangianStructure() {
  auto add = [this](Eigen::Index row, Eigen::Index column) {
    lagrangian_rows_.push_back(static_cast<int>(row));
    lagrangian_columns_.push_back(static_cast<int>(column));
  };
  const int m = n_ + k_;
  for (int i = 0; i < horizon_; ++i) {
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c <= r; ++c) add(state_offset(i) + r, state_offset(i) + c);
    }
  }
  for (int r = 0; r < n_; ++r) {
    for (int c = 0; c <= r; ++c) add(state_offset(horizon_) + r, state_offset(horizon_) + c);
  }
  for (int i = 0; i + 1 < horizon_; ++i) {
    for (int j = 0; j < k_; ++j) add(input_offset(i + 1) + j, input_offset(i) + j);
  }
}

// block += factor (dh/dx^T Q dh/dx + sum_j Q_j e_j d2h_j/dx2), e = h(x) - r: the Hessian of
// factor / 2 ||h(x) - r||^2_Q.
void MultipleShootingProblem::AddOutputCostHessian(const VectorConstRef& x,
                                                   const VectorConstRef& reference,
                                                   double factor, MatrixRef block) {
  plant_.Output(x, output_);
  output_ -= reference;
  plant_.OutputJacobian(x, output_jacobian_);
  plant_.OutputSecondDerivatives(x, output_hessians_);
  weighted_output_jacobian_.noalias() = output_weight_.asDiagonal() * output_jacobian_;
  block.noalias() += factor * output_jacobian_.transpose() * weighted_output_jacobian_;
  for (int j = 0; j < p_; ++j) {
    block += (factor * output_weight_(j) * output_(j)) *
             output_hessians_.middleCols(static_cast<Eigen::Index>(j) * n_, n_);
  }
}

void MultipleShootingProblem::LagrangianHessianValues(const VectorConstRef& w,
                                                      double objective_factor,
                                                      const VectorConstRef& multipliers,
                                                      VectorRef values) {
  if (!second_order_) {
    ThrowInvalidArgument(kShootingContext, "hessian", "\"" + options_.hessian + "\"",
                         "\"exact\" for the Lagrangian's Hessian");
  }
  const int m = n_ + k_;
  Eigen::Index next = 0;
  for (int i = 0; i < horizon_; ++i) {
    const double t = t0_ + i * sample_period_;
    second_order_->Integrate(t, t + sample_period_, second_order_grid_,
                             w.segment(state_offset(i), n_), w.segment(input_offset(i), k_),
                             second_order_result_);
    stage_block_.setZero();
    for (int r = 0; r < n_; ++r) {
      stage_block_ += multipliers(static_cast<Eigen::Index>(i + 1) * n_ + r) *
                      second_order_result_.d2x.middleCols(static_cast<Eigen::Index>(r) * m, m);
    }
    if (i >= 1) {
      AddOutputCostHessian(w.segment(state_offset(i), n_), references_.col(i),
                           2.0 * objective_factor, stage_block_.topLeftCorner(n_, n_));
    }
    for (int j = 0; j < k_; ++j) {
      const double r = 2.0 * objective_factor * input_change_weight_(j);
      stage_block_(n_ + j, n_ + j) += i + 1 < horizon_ ? 2.0 * r : r;
    }
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c <= r; ++c) values(next++) = stage_block_(r, c);
    }
  }
  auto terminal = stage_block_.topLeftCorner(n_, n_);
  terminal.setZero();
  AddOutputCostHessian(w.segment(state_offset(horizon_), n_), references_.col(horizon_),
                       2.0 * objective_factor * options_.terminal_weight, terminal);
  for (int r = 0; r < n_; ++r) {
    for (int c = 0; c <= r; ++c) values(next++) = terminal(r, c);
  }
  for (int i = 0; i + 1 < horizon_; ++i) {
    for (int j = 0; j < k_; ++j) values(next++) = -2.0 * objective_factor * input_change_weight_(j);
  }
}

Matrix MultipleShootingProblem::DenseLagrangianHessian(const VectorConstRef& w,
                                                       double objective_factor,
                                                       const VectorConstRef& multipliers) {
  Vector values(static_cast<Eigen::Index>(lagrangian_hessian_nonzeros()));
  LagrangianHessianValues(w, objective_factor, multipliers, values);
  Matrix hessian = Matrix::Zero(variable_count(), variable_count());
  for (std::size_t e = 0; e < lagrangian_hessian_nonzeros(); ++e) {
    const int row = lagrangian_rows_[e];
    const int column = lagrangian_columns_[e];
    hessian(row, column) += values(static_cast<Eigen::Index>(e));
    if (row != column) hessian(column, row) += values(static_cast<Eigen::Index>(e));
  }
  return hessian;
}

}  // namespace lookahead
