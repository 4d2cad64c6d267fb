#include "test_utilities/discrete_lti_flow.h"

namespace lookahead::test {

Matrix AugmentedLtiMatrix(const LtiPlant& plant) {
  const Eigen::Index n = plant.state_dimension();
  const Eigen::Index k = plant.input_dimension();
  Matrix M = Matrix::Zero(n + k + 1, n + k + 1);
  M.topLeftCorner(n, n) = plant.A();
  M.block(0, n, n, k) = plant.B();
  M.block(0, n + k, n, 1) = plant.d();
  return M;
}

Matrix DiscreteLtiPropagator(const LtiPlant& plant, double T, int steps, int order) {
  const Matrix hM = AugmentedLtiMatrix(plant) * (T / steps);
  const Eigen::Index size = hM.rows();
  Matrix step = Matrix::Identity(size, size);
  Matrix term = Matrix::Identity(size, size);
  for (int j = 1; j <= order; ++j) {
    term = term * hM / j;
    step += term;
  }
  Matrix propagator = Matrix::Identity(size, size);
  for (int i = 0; i < steps; ++i) propagator = step * propagator;
  return propagator;
}

}  // namespace lookahead::test
