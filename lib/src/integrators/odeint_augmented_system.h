#pragma once
// Private to the odeint integrators: the Boost.Odeint configuration for an Eigen state and the
// right-hand sides odeint calls (the plain state and the augmented variational system).
//
// Augmented state z = (x, vec(W)), W = [dx/dx0 | dx/du] (n x (n + k), column-major), size
// n + n (n + k). Its right-hand side is
//   x' = f(t, x, u),   W' = df/dx W + [0 | df/du],
// the variational equation of x' = f with u held. W(t0) = [I | 0].

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_statistics.h"
#include "lookahead/systems/ode_system.h"

namespace lookahead::odeint_detail {

// Eigen vectors through odeint's vector-space algebra (eigen.hpp supplies abs, norm_inf and the
// is_resizeable / same_size / resize specialisations). always_resizer compares sizes on every
// step (a cheap check, no allocation) and resizes odeint's internal buffers only when a system
// of another dimension arrives; the default initially_resizer would size them once and never
// again.
using OdeintAlgebra = boost::numeric::odeint::vector_space_algebra;
using OdeintOperations = boost::numeric::odeint::default_operations;
using OdeintResizer = boost::numeric::odeint::always_resizer;

// Size of the augmented state for n states and k inputs.
inline Eigen::Index AugmentedSize(Eigen::Index n, Eigen::Index k) { return n + n * (n + k); }

// Writes z = (x, vec([I | 0])), resizing z only when its size differs.
inline void InitializeAugmentedState(const VectorConstRef& x, Eigen::Index k, Vector& z) {
  const Eigen::Index n = x.size();
  if (z.size() != AugmentedSize(n, k)) z.resize(AugmentedSize(n, k));
  z.head(n) = x;
  Eigen::Map<Matrix> sensitivities(z.data() + n, n, n + k);
  sensitivities.setZero();
  sensitivities.leftCols(n).setIdentity();
}

// Writes z = (x, vec(0)) for the input sensitivity alone (W = dx/du, n x k), resizing z only
// when its size differs.
inline void InitializeInputAugmentedState(const VectorConstRef& x, Eigen::Index k, Vector& z) {
  const Eigen::Index n = x.size();
  if (z.size() != n + n * k) z.resize(n + n * k);
  z.head(n) = x;
  z.tail(n * k).setZero();
}

// Reads x and dx/du back out of z = (x, vec(dx/du)).
inline void ExtractInputAugmentedState(const Vector& z, VectorRef x, MatrixRef dx_du) {
  const Eigen::Index n = x.size();
  x = z.head(n);
  dx_du = Eigen::Map<const Matrix>(z.data() + n, n, dx_du.cols());
}

// Reads x, dx/dx0 and dx/du back out of z.
inline void ExtractAugmentedState(const Vector& z, VectorRef x, MatrixRef dx_dx0, MatrixRef dx_du) {
  const Eigen::Index n = x.size();
  const Eigen::Index k = dx_du.cols();
  x = z.head(n);
  const Eigen::Map<const Matrix> sensitivities(z.data() + n, n, n + k);
  dx_dx0 = sensitivities.leftCols(n);
  dx_du = sensitivities.rightCols(k);
}

// x' = f(t, x, u) in odeint's system signature. Copied by value into odeint's calls, so it
// holds pointers only; counts one rhs evaluation per call.
class StateRightHandSide {
 public:
  StateRightHandSide(const OdeSystem& system, const VectorConstRef& u,
                     IntegratorStatistics& statistics)
      : system_(&system), u_(&u), statistics_(&statistics) {}

  void operator()(const Vector& x, Vector& xdot, double t) const {
    system_->Dynamics(t, x, *u_, xdot);
    ++statistics_->rhs_evaluations;
  }

 private:
  const OdeSystem* system_;
  const VectorConstRef* u_;
  IntegratorStatistics* statistics_;
};

// Preallocated Jacobian storage of the augmented right-hand side.
struct JacobianScratch {
  Matrix dfdx;  // n x n
  Matrix dfdu;  // n x k

  // Resizes only when the dimensions change.
  void Resize(Eigen::Index n, Eigen::Index k) {
    if (dfdx.rows() != n || dfdx.cols() != n) dfdx.resize(n, n);
    if (dfdu.rows() != n || dfdu.cols() != k) dfdu.resize(n, k);
  }
};

// (x, W)' = (f, df/dx W + [0 | df/du]) in odeint's system signature, W = [dx/dx0 | dx/du]; with
// input_only, W = dx/du and W' = df/dx W + df/du. One call evaluates f and the Jacobians once
// (one DynamicsAndJacobians call) and counts one rhs, one Jacobian and one sensitivity-rhs
// evaluation. Works on Eigen::Map views of z and z', so it allocates nothing.
class AugmentedRightHandSide {
 public:
  /// @pre scratch.Resize(n, k) has been called for this system.
  AugmentedRightHandSide(const OdeSystem& system, const VectorConstRef& u, JacobianScratch& scratch,
                         IntegratorStatistics& statistics, bool input_only = false)
      : system_(&system), u_(&u), scratch_(&scratch), statistics_(&statistics),
        input_only_(input_only) {}

  void operator()(const Vector& z, Vector& zdot, double t) const {
    const Eigen::Index n = scratch_->dfdx.rows();
    const Eigen::Index k = scratch_->dfdu.cols();
    const Eigen::Index columns = input_only_ ? k : n + k;
    system_->DynamicsAndJacobians(t, z.head(n), *u_, zdot.head(n), scratch_->dfdx,
                                  scratch_->dfdu);
    const Eigen::Map<const Matrix> sensitivities(z.data() + n, n, columns);
    Eigen::Map<Matrix> sensitivities_dot(zdot.data() + n, n, columns);
    // W' = df/dx W, then the forcing df/du on the dx/du block.
    sensitivities_dot.noalias() = scratch_->dfdx * sensitivities;
    sensitivities_dot.rightCols(k) += scratch_->dfdu;
    ++statistics_->rhs_evaluations;
    ++statistics_->jacobian_evaluations;
    ++statistics_->sensitivity_rhs_evaluations;
  }

 private:
  const OdeSystem* system_;
  const VectorConstRef* u_;
  JacobianScratch* scratch_;
  IntegratorStatistics* statistics_;
  bool input_only_;
};

}  // namespace lookahead::odeint_detail
