#pragma once
// Private: solves J d = b for the Newton-Raphson direction. kLu: a preallocated LU, refusing
// J whose reciprocal condition number is below a threshold (SingularJacobianError); kDamped
// and kPseudoInverse: from the SVD of J, never refusing a finite J (see NewtonStepConfig).

#include <Eigen/LU>
#include <Eigen/SVD>

#include "lookahead/control/newton_step.h"
#include "lookahead/core/types.h"

namespace lookahead::internal {

class NewtonDirectionSolver {
 public:
  // Up to this k the LU and its condition estimate live in bounded-size storage (no heap
  // allocation per solve: Eigen's rcond estimator sizes its work vectors like the matrix);
  // beyond it a dynamic LU is used, which allocates in rcond.
  static constexpr int kMaxBoundedSize = 8;

  NewtonDirectionSolver(Eigen::Index k, double min_reciprocal_condition,
                        NewtonStepConfig step = {});

  // direction = J^{-1} b (or its regularised form). t is the time reported in the error.
  // Throws SingularJacobianError when rcond(J) < threshold or is not finite (kLu), or when J is
  // not finite (every method).
  void Solve(double t, const MatrixConstRef& jacobian, const VectorConstRef& b,
             VectorRef direction);

  // The reciprocal condition number of the last Solve: kLu the LU's 1-norm estimate (1 for a
  // finite nonzero scalar, 0 for a zero one); the SVD methods s_min / s_max (2-norm, exact).
  double last_reciprocal_condition() const { return last_reciprocal_condition_; }

 private:
  using BoundedMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxBoundedSize,
                    kMaxBoundedSize>;

  // The LU step of Solve for k > 1 on either LU type.
  template <class Lu>
  void SolveWith(Lu& lu, double t, const MatrixConstRef& jacobian, const VectorConstRef& b,
                 VectorRef direction);
  void SolveLu(double t, const MatrixConstRef& jacobian, const VectorConstRef& b,
               VectorRef direction);
  void SolveBySvd(double t, const MatrixConstRef& jacobian, const VectorConstRef& b,
                  VectorRef direction);

  double min_reciprocal_condition_;
  NewtonStepConfig step_;
  Eigen::PartialPivLU<BoundedMatrix> bounded_lu_;  // k <= kMaxBoundedSize
  Eigen::PartialPivLU<Matrix> lu_;                 // k > kMaxBoundedSize
  Eigen::JacobiSVD<Matrix, Eigen::NoQRPreconditioner> svd_;  // kDamped, kPseudoInverse
  Vector projected_;                                         // U^T b, k
  double last_reciprocal_condition_ = 0.0;
};

}  // namespace lookahead::internal
