#pragma once
/// @file
/// Spectra for the stability analysis: eigenvalues, spectral radius, and the stability
/// indicator of a loop discretisation from the eigenvalues of the continuous Jacobian J (the
/// spectral abscissa itself is in lti_closed_form.h). By the spectral mapping theorem the
/// eigenvalues of R(dt J) are R(dt lambda_i), so rho(R(dt J)) = max_i |R(dt lambda_i)|: no matrix
/// polynomial needs to be formed.

#include <complex>

#include "lookahead/analysis/discrete_step_jacobian.h"
#include "lookahead/core/types.h"

namespace lookahead {

/// Complex eigenvalues of a square matrix.
using ComplexVector = Eigen::VectorXcd;

/// The eigenvalues of the square, finite matrix M (real Schur / QR iteration).
/// @throws std::invalid_argument when M is not square or not finite; SolverError when the QR
///   iteration does not converge.
ComplexVector Eigenvalues(const MatrixConstRef& M);

/// max |lambda| over the eigenvalues of the square matrix M.
/// @throws as Eigenvalues.
double SpectralRadius(const MatrixConstRef& M);

/// max |R(dt lambda_i)| over the given eigenvalues of J: the spectral radius of one loop step.
/// For kContinuous: max |exp(lambda_i)|, the radius of the time-1 flow.
/// @throws std::invalid_argument when eigenvalues is empty or dt <= 0 (discrete schemes).
double LoopSpectralRadius(const LoopDiscretization& loop, const ComplexVector& eigenvalues);

/// The scalar whose sign decides stability, negative when stable:
/// rho(R(dt J)) - 1 for a discrete scheme, max Re(lambda_i) for kContinuous.
/// @throws as LoopSpectralRadius.
double StabilityIndicator(const LoopDiscretization& loop, const ComplexVector& eigenvalues);

/// The asymptotic growth rate per unit time of the loop's deviation from the equilibrium:
/// ln(rho) / dt for a discrete scheme, max Re(lambda_i) for kContinuous (positive: unstable).
/// @throws as LoopSpectralRadius.
double GrowthRatePerUnitTime(const LoopDiscretization& loop, const ComplexVector& eigenvalues);

}  // namespace lookahead
