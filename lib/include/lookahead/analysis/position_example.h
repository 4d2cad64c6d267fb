#pragma once
/// @file
/// Closed forms of the position example with drag (paper Eqs. 26-31, Proposition 2):
/// x1' = x2 - r, x2' = a x2 + u, y = x1. All formulas need a != 0 (the a = 0 limit is the
/// general block-exponential closed form in lti_closed_form.h).

#include <array>

#include "lookahead/core/types.h"

namespace lookahead {

/// g(u) of Eq. 28: x1 + (e^{aT} - 1) x2 / a + (e^{aT} - 1) u / a^2 - T u / a - r T.
/// @throws std::invalid_argument when a == 0, T <= 0 or an argument is not finite.
double PositionExamplePrediction(double a, double T, double ramp_slope, double x1, double x2,
                                 double u);

/// dg/du of Eq. 29: (e^{aT} - 1 - a T) / a^2.
double PositionExampleInputDerivative(double a, double T);

/// Phi_T of Eq. 30 with its last row scaled by alpha (3 x 3).
Matrix PositionExampleClosedLoopMatrix(double a, double T, double alpha = 1.0);

/// Coefficients {1, c2, c1, c0} of the characteristic polynomial of the alpha-scaled Phi_T:
/// lambda^3 + (alpha - a) lambda^2 + alpha a^2 T / D lambda + alpha a^2 / D, D = e^{aT} - 1 - aT
/// (Eq. 31 at alpha = 1).
std::array<double, 4> PositionExampleCharacteristicPolynomial(double a, double T,
                                                              double alpha = 1.0);

/// First column {c3, c2, c1, c0} of the Routh table of that polynomial (Proposition 2's proof).
std::array<double, 4> PositionExampleRouthColumn(double a, double T, double alpha = 1.0);

/// Proposition 2 (with speed-up): Phi_T is Hurwitz iff a < alpha and T > 1 / (alpha - a).
bool PositionExampleIsStable(double a, double T, double alpha = 1.0);

/// The continuous stability boundary T* = 1 / (alpha - a); @throws when a >= alpha.
double PositionExampleCriticalHorizon(double a, double alpha = 1.0);

}  // namespace lookahead
