#pragma once
/// @file
/// The exact flow of an LTI plant x' = A x + B u + d over a horizon T with u held constant
/// (paper Eqs. 17-18), through the block matrix exponential
///   exp([[A, B, d], [0, 0, 0], [0, 0, 0]] T) = [[e^{AT}, Gamma_T, gamma_T], [0, I, 0], [0, 0, 1]]
/// with Gamma_T = int_0^T e^{As} ds B and gamma_T = int_0^T e^{As} ds d; valid for any A,
/// singular included. A property of the plant: the predictor's closed-form route and the
/// analysis' closed forms (analysis/lti_closed_form.h) both start from it.

#include "lookahead/core/types.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {

/// The exact flow of x' = A x + B u + d over a horizon T:
/// x(T) = transition x(0) + input_gain u + offset.
struct LtiFlow {
  Matrix transition;  ///< e^{AT}, n x n
  Matrix input_gain;  ///< Gamma_T = int_0^T e^{As} ds B, n x k
  Vector offset;      ///< gamma_T = int_0^T e^{As} ds d, n
};

/// @throws std::invalid_argument when T < 0 or not finite.
LtiFlow ComputeLtiFlow(const LtiPlant& plant, double T);

}  // namespace lookahead
