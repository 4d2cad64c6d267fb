#include "test_utilities/extended_lti_closed_form.h"

namespace lookahead::test {

ExtendedMatrix ExtendedMatrixExponential(const ExtendedMatrix& M) {
  const Eigen::Index size = M.rows();
  ExtendedReal norm = 0;
  for (Eigen::Index i = 0; i < size; ++i) {
    ExtendedReal row = 0;
    for (Eigen::Index j = 0; j < size; ++j) row += abs(M(i, j));
    norm = std::max(norm, row);
  }
  int squarings = 0;
  ExtendedReal scale = 1;
  while (norm * scale > 0.5) {
    scale /= 2;
    ++squarings;
  }
  const ExtendedMatrix scaled = M * scale;
  ExtendedMatrix sum = ExtendedMatrix::Identity(size, size);
  ExtendedMatrix term = ExtendedMatrix::Identity(size, size);
  // ||scaled|| <= 1/2: term j is below 2^-j / j!, so 60 terms reach far below 1e-60.
  for (int j = 1; j <= 60; ++j) {
    term = ExtendedMatrix(term * scaled) / ExtendedReal(j);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = ExtendedMatrix(sum * sum);
  return sum;
}

ExtendedLtiPrediction PredictLtiExtended(const LtiPlant& plant, const VectorConstRef& x0,
                                         const VectorConstRef& u, double T) {
  const Eigen::Index n = plant.state_dimension();
  const Eigen::Index k = plant.input_dimension();
  const ExtendedReal horizon(T);
  ExtendedMatrix M = ExtendedMatrix::Zero(n + k + 1, n + k + 1);
  M.topLeftCorner(n, n) = ToExtendedMatrix(plant.A()) * horizon;
  M.block(0, n, n, k) = ToExtendedMatrix(plant.B()) * horizon;
  M.block(0, n + k, n, 1) = ToExtendedVector(plant.d()) * horizon;
  const ExtendedMatrix E = ExtendedMatrixExponential(M);
  ExtendedLtiPrediction p;
  p.dx_dx0 = E.topLeftCorner(n, n);
  p.dx_du = E.block(0, n, n, k);
  p.x = p.dx_dx0 * ToExtendedVector(x0) + p.dx_du * ToExtendedVector(u) + E.col(n + k).head(n);
  const ExtendedMatrix C = ToExtendedMatrix(plant.C());
  p.g = C * p.x;
  p.dg_du = C * p.dx_du;
  return p;
}

}  // namespace lookahead::test
