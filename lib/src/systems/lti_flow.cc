#include "lookahead/systems/lti_flow.h"

#include <unsupported/Eigen/MatrixFunctions>

#include "lookahead/core/validation.h"

namespace lookahead {

LtiFlow ComputeLtiFlow(const LtiPlant& plant, double T) {
  RequireNonNegative("ComputeLtiFlow", "T", T);
  const Eigen::Index n = plant.A().rows();
  const Eigen::Index k = plant.B().cols();
  // exp([[A, B, d], [0, 0, 0], [0, 0, 0]] T) = [[e^{AT}, Gamma_T, gamma_T], [0, I, 0], [0, 0, 1]]:
  // the top block row solves x' = A x + B u + d with u, 1 constant (their rows are zero), and is
  // valid for singular A, where A^{-1}(e^{AT} - I) does not exist.
  const Eigen::Index size = n + k + 1;
  Matrix augmented = Matrix::Zero(size, size);
  augmented.topLeftCorner(n, n) = plant.A() * T;
  augmented.block(0, n, n, k) = plant.B() * T;
  augmented.block(0, n + k, n, 1) = plant.d() * T;
  const Matrix exponential = augmented.exp();
  LtiFlow flow;
  flow.transition = exponential.topLeftCorner(n, n);
  flow.input_gain = exponential.block(0, n, n, k);
  flow.offset = exponential.block(0, n + k, n, 1);
  return flow;
}

}  // namespace lookahead
