#pragma once
// The LTI closed form of the lookahead in extended precision (cpp_bin_float_50), for checking
// reference-mp to 1e-30: x(T) = Phi x0 + Gamma_u u + Gamma_d from the exponential of the block
// matrix M = [[A, B, d], [0, 0, 0], [0, 0, 0]] T (size n + k + 1), evaluated by scaling and
// squaring of its Taylor series in cpp_bin_float_50 (the double PredictLti uses a Pade
// approximant and is exact to ~1e-15 only).

#include "lookahead/core/extended_precision.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead::test {

struct ExtendedLtiPrediction {
  ExtendedVector x;        // x(T)
  ExtendedMatrix dx_dx0;   // Phi = e^{AT}
  ExtendedMatrix dx_du;    // Gamma_u = int_0^T e^{As} ds B
  ExtendedVector g;        // C x(T)
  ExtendedMatrix dg_du;    // C Gamma_u
};

// exp(M) of a square matrix: M / 2^s with ||M / 2^s||_inf <= 1/2, the Taylor series to the
// first term below 1e-60 of the partial sum, then s squarings.
ExtendedMatrix ExtendedMatrixExponential(const ExtendedMatrix& M);

// The closed form of plant from x0 with u held over [0, T].
ExtendedLtiPrediction PredictLtiExtended(const LtiPlant& plant, const VectorConstRef& x0,
                                         const VectorConstRef& u, double T);

}  // namespace lookahead::test
