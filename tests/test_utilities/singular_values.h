#pragma once
/// @file
/// Singular values and the norms read off them, for the tests' tolerances: one JacobiSVD
/// instantiation for the whole suite instead of one per test file.

#include "lookahead/core/types.h"

namespace lookahead::test {

/// The singular values of M, largest first (two-sided Jacobi SVD).
Vector SingularValues(const Matrix& M);

/// sigma_max / sigma_min of M (the 2-norm condition number; infinite when M is singular).
double ConditionNumber(const Matrix& M);

/// sigma_max of M, the 2-norm |M|_2.
double SpectralNorm(const Matrix& M);

}  // namespace lookahead::test
