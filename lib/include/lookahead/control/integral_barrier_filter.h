#pragma once
/// @file
/// The integral control barrier function filter of Ames, Notomista, Wardi and Egerstedt
/// ("Integral control barrier functions for dynamically defined control laws", IEEE L-CSS
/// 2020): the nominal input rate replaced by the closest rate that keeps the input limits.

#include "lookahead/control/halfspace_projection.h"
#include "lookahead/control/input_limits.h"
#include "lookahead/core/types.h"

namespace lookahead {

/// For the constraints c_i(x, u) >= 0 and the nominal rate phi, returns
///   u' = argmin |v - phi|^2  s.t.  dc_i/du v + dc_i/dx f(x, u) >= -gamma c_i(x, u).
/// Box bounds alone (c = upper_i - u_i, c = u_i - lower_i) separate by component and the
/// solution is the clip of phi_i into [-gamma (u_i - lower_i), gamma (upper_i - u_i)]; one
/// general constraint alone has the closed form v = phi + max(0, beta - a^T phi) a / |a|^2
/// (a = dc/du, beta = -gamma c - dc/dx f); a box with constraints, or several constraints, go
/// to HalfspaceProjection. A constraint whose dc/du is zero cannot be steered by the rate and is
/// left out of the problem.
///
/// Holds scratch, so it is not thread-safe.
class IntegralBarrierFilter {
 public:
  /// @throws std::invalid_argument as ValidateInputLimits(limits, k).
  IntegralBarrierFilter(InputLimits limits, int state_dimension, int input_dimension);

  /// Replaces rate (the nominal phi, size k) by the filtered rate at (x, u) with f = f(x, u).
  /// @throws SolverError (flag "INFEASIBLE_INPUT_LIMITS") when the constraints' half-spaces
  ///   have no common point at t.
  void Apply(double t, const VectorConstRef& x, const VectorConstRef& u,
             const VectorConstRef& f, VectorRef rate);

  /// The limits kept.
  const InputLimits& limits() const { return limits_; }
  /// True when f(x, u) is read (a general constraint depends on x); box limits do not need it.
  bool needs_dynamics() const { return !limits_.constraints.empty(); }
  /// Constraints that changed the last rate (clipped components or positive multipliers).
  int last_active_count() const { return last_active_count_; }

 private:
  void ClipToBox(const VectorConstRef& u, VectorRef rate);
  void ApplyOneConstraint(const VectorConstRef& x, const VectorConstRef& u,
                          const VectorConstRef& f, VectorRef rate);
  void ApplyGeneral(double t, const VectorConstRef& x, const VectorConstRef& u,
                    const VectorConstRef& f, VectorRef rate);

  InputLimits limits_;
  int n_;
  int k_;
  int last_active_count_ = 0;
  Vector dc_dx_;  // n
  Vector dc_du_;  // k
  Matrix rows_;   // m x k: the constraints' rows a_i
  Vector bounds_; // m: beta_i
  Vector nominal_;
  Vector solution_;
  HalfspaceProjection projection_;
};

}  // namespace lookahead
