#pragma once
/// @file
/// Closed forms of the lookahead for LTI plants x' = A x + B u + d, y = C x (paper Eqs. 17-22),
/// valid for any A, singular included, through the block matrix exponential
///   exp([[A, B, d], [0, 0, 0], [0, 0, 0]] T) = [[e^{AT}, Gamma_T, gamma_T], [0, I, 0], [0, 0, 1]]
/// with Gamma_T = int_0^T e^{As} ds B and gamma_T = int_0^T e^{As} ds d (the flow itself,
/// LtiFlow and ComputeLtiFlow, is the plant's: systems/lti_flow.h).

#include "lookahead/core/types.h"
#include "lookahead/systems/lti_flow.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {

/// g(u) = C (e^{AT} x + Gamma_T u + gamma_T) and its Jacobians (Eqs. 17-18).
struct LtiPrediction {
  Vector g;       ///< p
  Matrix dg_du;   ///< C Gamma_T, p x k
  Matrix dg_dx;   ///< C e^{AT}, p x n
};

/// @throws std::invalid_argument on T <= 0 or sizes of x, u that do not match the plant.
LtiPrediction PredictLti(const LtiPlant& plant, const VectorConstRef& x, const VectorConstRef& u,
                         double T);

/// Psi_T = (C Gamma_T)^{-1} (Eq. 21 with Gamma_T in place of A^{-1}(e^{AT} - I) B).
/// @throws std::invalid_argument when the plant is not square (p != k) or C Gamma_T is singular.
Matrix LtiReferenceGain(const LtiPlant& plant, double T);

/// Phi_T of the closed loop z = (x, u) with the speed-up alpha (Eq. 20 with its last block row
/// scaled by alpha): [[A, B], [-alpha Psi_T C e^{AT}, -alpha I]].
/// @throws std::invalid_argument as LtiReferenceGain, or alpha <= 0.
Matrix LtiClosedLoopMatrix(const LtiPlant& plant, double T, double alpha = 1.0);

/// True when every eigenvalue of the square matrix M has real part < -margin.
bool IsHurwitz(const MatrixConstRef& M, double margin = 0.0);

/// max Re(lambda) over the eigenvalues of the square matrix M.
double SpectralAbscissa(const MatrixConstRef& M);

}  // namespace lookahead
