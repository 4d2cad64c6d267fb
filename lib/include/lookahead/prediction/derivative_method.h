#pragma once
/// @file
/// How the predictor computes dg/du (and dg/dx): the strategies behind Predictor.

#include <string>
#include <vector>

namespace lookahead {

/// The derivative methods of the lookahead prediction.
enum class DerivativeMethod {
  /// The lookahead integrator's own sensitivities (exact derivative of a fixed-step map, or the
  /// variational equation integrated by an adaptive scheme).
  kIntegrator,
  /// Central differences of g, step h_j = cbrt(eps) max(1, |z_j|) (CentralDifferenceStep).
  kFiniteDifference,
  /// The LTI closed form (Eqs. 17-18); only for LtiPlant.
  kAnalytic,
};

/// Parses "integrator", "finite-difference" or "analytic".
/// @throws std::invalid_argument for any other name, listing the valid names.
DerivativeMethod ParseDerivativeMethod(const std::string& name);

/// The derivative method names, from the one table ParseDerivativeMethod and
/// DerivativeMethodName read: integrator, finite-difference, analytic.
const std::vector<std::string>& DerivativeMethodNames();

/// The name ParseDerivativeMethod accepts for m.
std::string DerivativeMethodName(DerivativeMethod method);

}  // namespace lookahead
