#pragma once
/// @file
/// Exact results of fixed-step schemes on LTI plants. On x' = A x + B u + d the augmented state
/// w = (x, u, 1) obeys w' = M w with M = [[A, B, d], [0, 0, 0], [0, 0, 0]]; one step of a
/// Runge-Kutta scheme is w -> R(h M) w with its stability polynomial R, so N steps are R(hM)^N.

#include "lookahead/core/types.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead::test {

/// M of the augmented LTI system.
Matrix AugmentedLtiMatrix(const LtiPlant& plant);

/// R(hM)^N for Euler (R(z) = 1 + z) or RK4 (R(z) = sum_{j<=4} z^j / j!), with h = T / N.
/// Returns the (n + k + 1) square matrix whose top block rows give x(T) = P [x0; u; 1].
Matrix DiscreteLtiPropagator(const LtiPlant& plant, double T, int steps, int order);

}  // namespace lookahead::test
