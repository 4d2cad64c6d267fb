#include "newton_direction_solver.h"

#include <cmath>

#include "lookahead/core/errors.h"

namespace lookahead::internal {

NewtonDirectionSolver::NewtonDirectionSolver(Eigen::Index k, double min_reciprocal_condition)
    : min_reciprocal_condition_(min_reciprocal_condition),
      bounded_lu_(k <= kMaxBoundedSize ? k : 0),
      lu_(k <= kMaxBoundedSize ? 0 : k) {}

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

}  // namespace lookahead::internal
