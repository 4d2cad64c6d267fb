#pragma once
// Private: solves J d = b for the Newton-Raphson direction with a preallocated LU, refusing
// J whose reciprocal condition number is below a threshold (SingularJacobianError).

#include <Eigen/LU>

#include "lookahead/core/types.h"

namespace lookahead::internal {

class NewtonDirectionSolver {
 public:
  // Up to this k the LU and its condition estimate live in bounded-size storage (no heap
  // allocation per solve: Eigen's rcond estimator sizes its work vectors like the matrix);
  // beyond it a dynamic LU is used, which allocates in rcond.
  static constexpr int kMaxBoundedSize = 8;

  NewtonDirectionSolver(Eigen::Index k, double min_reciprocal_condition);

  // direction = J^{-1} b. t is the time reported in the error.
  // Throws SingularJacobianError when rcond(J) < threshold or is not finite.
  void Solve(double t, const MatrixConstRef& jacobian, const VectorConstRef& b,
             VectorRef direction);

  // The estimate of the last Solve (1 for a finite nonzero scalar, 0 for a zero one).
  double last_reciprocal_condition() const { return last_reciprocal_condition_; }

 private:
  using BoundedMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxBoundedSize,
                    kMaxBoundedSize>;

  // The LU step of Solve for k > 1 on either LU type.
  template <class Lu>
  void SolveWith(Lu& lu, double t, const MatrixConstRef& jacobian, const VectorConstRef& b,
                 VectorRef direction);

  double min_reciprocal_condition_;
  Eigen::PartialPivLU<BoundedMatrix> bounded_lu_;  // k <= kMaxBoundedSize
  Eigen::PartialPivLU<Matrix> lu_;                 // k > kMaxBoundedSize
  double last_reciprocal_condition_ = 0.0;
};

}  // namespace lookahead::internal
