#pragma once
/// @file
/// The system every integrator advances: x' = f(t, x, u) with the input u held constant over
/// the interval. Plants are autonomous (they ignore t); the closed loop is not (r(t + T)).

#include <memory>

#include "lookahead/core/types.h"
#include "lookahead/kernels/fixed_step_run.h"

namespace lookahead {

class ExtendedPrecisionModel;  // systems/extended_precision_model.h (Boost.Multiprecision)

/// x' = f(t, x, u), x in R^n, u in R^k (k may be 0).
///
/// Implementations write into caller-owned storage and must not allocate in Dynamics or
/// DynamicsJacobians when they provide analytic Jacobians: the integrators call them in their
/// innermost loop. Implementations must be safe to call concurrently from several threads
/// (const, no mutable scratch), so one system can serve several integrators.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  /// n, the state dimension (>= 1).
  virtual int state_dimension() const = 0;
  /// k, the dimension of the held input (>= 0).
  virtual int input_dimension() const = 0;

  /// Writes f(t, x, u) into xdot (size n).
  virtual void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                        VectorRef xdot) const = 0;

  /// True when DynamicsJacobians is exact (overridden), false for the finite-difference default.
  virtual bool has_analytic_jacobians() const { return false; }

  /// Writes df/dx (n x n) and df/du (n x k) at (t, x, u).
  ///
  /// The default is central finite differences on Dynamics, coordinate j perturbed by
  /// h_j = cbrt(eps) * max(1, |z_j|): truncation error O(h^2) balances rounding O(eps / h),
  /// leaving an error of about eps^(2/3) ~ 4e-11 relative. The default allocates scratch; give
  /// analytic Jacobians on hot paths.
  virtual void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                                 MatrixRef dfdx, MatrixRef dfdu) const;

  /// Writes f(t, x, u) into xdot and df/dx, df/du into dfdx, dfdu in one call: the fixed-step
  /// schemes' sensitivity loops call this once per stage instead of Dynamics and
  /// DynamicsJacobians, so a plant can share work between them (e.g. sin and cos of one angle)
  /// and one virtual call is saved. Must write exactly what the two calls write. The default
  /// calls Dynamics, then DynamicsJacobians.
  virtual void DynamicsAndJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                                    VectorRef xdot, MatrixRef dfdx, MatrixRef dfdu) const;

  /// The fixed-step schemes' fast path: a system that compiles their loops into its own code
  /// (FixedSizePlant does, from fixed_step_kernels.h) runs the whole of run there, with no
  /// virtual call per stage, and returns true. The default returns false, and the integrator
  /// runs the same loop through the functions above. Must write what that loop writes.
  virtual bool RunFixedStepKernel(const FixedStepRun& /*run*/) const { return false; }

  /// The same system in extended precision (f, df/dx, df/du and, for a plant, h and dh/dx in
  /// cpp_bin_float_50), for the reference-mp integrator; nullptr (the default) for a system
  /// written for double only, which reference-mp refuses by name. The built-in
  /// InvertedPendulumPlant and LtiPlant provide one; a FixedSizePlant of one's own can return
  /// MakeFixedSizeExtendedPrecisionModel(*this) from a .cc file that includes
  /// systems/extended_precision_model.h.
  virtual std::shared_ptr<const ExtendedPrecisionModel> extended_precision_model() const {
    return nullptr;
  }
};

}  // namespace lookahead
