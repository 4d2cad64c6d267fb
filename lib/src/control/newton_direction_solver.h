#pragma once
// Private: solves J d = b for the Newton-Raphson direction with a preallocated LU, refusing
// J whose reciprocal condition number is below a threshold (SingularJacobianError).

#include <Eigen/LU>

#include "lookahead/core/types.h"

namespace lookahead::internal {

class NewtonDirectionSolver {
 public:
  NewtonDirectionSolver(Eigen::Index k, double min_reciprocal_condition);

  // direction = J^{-1} b. t is the time reported in the error.
  // Throws SingularJacobianError when rcond(J) < threshold or is not finite.
  void Solve(double t, const MatrixConstRef& jacobian, const VectorConstRef& b,
             VectorRef direction);

  // The estimate of the last Solve (1 for a finite nonzero scalar, 0 for a zero one).
  double last_reciprocal_condition() const { return last_reciprocal_condition_; }

 private:
  double min_reciprocal_condition_;
  Eigen::PartialPivLU<Matrix> lu_;
  double last_reciprocal_condition_ = 0.0;
};

}  // namespace lookahead::internal
