#include "test_utilities/singular_values.h"

#include <Eigen/SVD>

namespace lookahead::test {

Vector SingularValues(const Matrix& M) { return Eigen::JacobiSVD<Matrix>(M).singularValues(); }

double ConditionNumber(const Matrix& M) {
  const Vector sigma = SingularValues(M);
  return sigma[0] / sigma[sigma.size() - 1];
}

double SpectralNorm(const Matrix& M) { return SingularValues(M)[0]; }

}  // namespace lookahead::test
