#include "newton_direction_solver.h"

#include <cmath>
#include <limits>

#include "lookahead/core/errors.h"

namespace lookahead::internal {

NewtonDirectionSolver::NewtonDirectionSolver(Eigen::Index k, double min_reciprocal_condition,
                                             NewtonStepConfig step)
    : min_reciprocal_condition_(min_reciprocal_condition),
      step_(step),
      bounded_lu_(k <= kMaxBoundedSize ? k : 0),
      lu_(k <= kMaxBoundedSize ? 0 : k),
      projected_(k) {
  if (step_.method != NewtonStepConfig::Method::kLu) {
    svd_ = Eigen::JacobiSVD<Matrix, Eigen::NoQRPreconditioner>(
        k, k, Eigen::ComputeFullU | Eigen::ComputeFullV);
  }
}

template <class Lu>
void NewtonDirectionSolver::SolveWith(Lu& lu, double t, const MatrixConstRef& jacobian,
                                      const VectorConstRef& b, VectorRef direction) {
  lu.compute(jacobian);
  last_reciprocal_condition_ = lu.rcond();
  // The negated comparison also refuses a NaN estimate; an exact zero is refused at any
  // threshold (the LU of a singular matrix has a zero pivot).
  if (!(last_reciprocal_condition_ >= min_reciprocal_condition_) ||
      !std::isfinite(last_reciprocal_condition_) || last_reciprocal_condition_ == 0.0) {
    throw SingularJacobianError(t, last_reciprocal_condition_, min_reciprocal_condition_);
  }
  direction = lu.solve(b);
}

void NewtonDirectionSolver::Solve(double t, const MatrixConstRef& jacobian,
                                  const VectorConstRef& b, VectorRef direction) {
  if (step_.method == NewtonStepConfig::Method::kLu) {
    SolveLu(t, jacobian, b, direction);
  } else {
    SolveBySvd(t, jacobian, b, direction);
  }
}

void NewtonDirectionSolver::SolveLu(double t, const MatrixConstRef& jacobian,
                                    const VectorConstRef& b, VectorRef direction) {
  if (jacobian.rows() == 1) {
    // A 1 x 1 matrix has condition number 1 unless it is zero (or not finite).
    const double d = jacobian(0, 0);
    last_reciprocal_condition_ =
        !std::isfinite(d) ? std::nan("") : (d != 0.0 ? 1.0 : 0.0);
    if (!(last_reciprocal_condition_ >= min_reciprocal_condition_) ||
        last_reciprocal_condition_ == 0.0) {
      throw SingularJacobianError(t, last_reciprocal_condition_, min_reciprocal_condition_);
    }
    direction(0) = b(0) / d;
    return;
  }
  if (jacobian.rows() <= kMaxBoundedSize) {
    SolveWith(bounded_lu_, t, jacobian, b, direction);
  } else {
    SolveWith(lu_, t, jacobian, b, direction);
  }
}

// d = V diag(w_i) U^T b with w_i = s_i / (s_i^2 + lambda^2) (damped) or 1 / s_i for s_i >=
// cutoff s_max, else 0 (pseudo-inverse).
void NewtonDirectionSolver::SolveBySvd(double t, const MatrixConstRef& jacobian,
                                       const VectorConstRef& b, VectorRef direction) {
  if (!jacobian.allFinite()) {
    last_reciprocal_condition_ = std::numeric_limits<double>::quiet_NaN();
    throw SingularJacobianError(t, last_reciprocal_condition_, 0.0);
  }
  svd_.compute(jacobian, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& s = svd_.singularValues();  // decreasing
  const double largest = s(0);
  const double smallest = s(s.size() - 1);
  last_reciprocal_condition_ = largest > 0.0 ? smallest / largest : 0.0;
  projected_.noalias() = svd_.matrixU().transpose() * b;
  const bool damped = step_.method == NewtonStepConfig::Method::kDamped;
  const double lambda2 = damped ? step_.damping_or_default() * step_.damping_or_default() : 0.0;
  const double floor = step_.cutoff_or_default() * largest;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    double weight = 0.0;
    if (damped) {
      weight = s(i) / (s(i) * s(i) + lambda2);
    } else if (s(i) > 0.0 && s(i) >= floor) {
      weight = 1.0 / s(i);
    }
    projected_(i) *= weight;
  }
  direction.noalias() = svd_.matrixV() * projected_;
}

}  // namespace lookahead::internal
