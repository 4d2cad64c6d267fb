#include "lookahead/analysis/closed_loop_jacobian.h"

#include <Eigen/LU>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

// dg/du whose reciprocal condition number is below this is refused: K would be meaningless.
constexpr double kMinReciprocalCondition = 1e-14;

}  // namespace

ClosedLoopLinearization LinearizeClosedLoop(Predictor& predictor, const Equilibrium& equilibrium,
                                            double t) {
  constexpr const char* kContext = "LinearizeClosedLoop";
  const Plant& plant = predictor.plant();
  const int n = plant.state_dimension();
  const int k = plant.input_dimension();
  RequireDimension(kContext, "equilibrium.x", equilibrium.x.size(), n);
  RequireDimension(kContext, "equilibrium.u", equilibrium.u.size(), k);
  ClosedLoopLinearization linearization{Matrix(n, n), Matrix(n, k), Matrix(k, n)};
  plant.DynamicsJacobians(t, equilibrium.x, equilibrium.u, linearization.dfdx,
                          linearization.dfdu);
  const Prediction& prediction = predictor.Predict(t, equilibrium.x, equilibrium.u, true);
  const Eigen::PartialPivLU<Matrix> lu(prediction.dg_du);
  const double rcond = lu.rcond();
  if (!(rcond >= kMinReciprocalCondition)) {
    throw SingularJacobianError(t, rcond, kMinReciprocalCondition);
  }
  // K = (dg/du)^{-1} dg/dx: the u-row of J is -alpha K dx - alpha du.
  linearization.feedback_gain = lu.solve(prediction.dg_dx);
  return linearization;
}

void AssembleClosedLoopJacobian(const ClosedLoopLinearization& linearization, double alpha,
                                MatrixRef jacobian) {
  constexpr const char* kContext = "AssembleClosedLoopJacobian";
  RequirePositive(kContext, "alpha", alpha);
  const Eigen::Index n = linearization.dfdx.rows();
  const Eigen::Index k = linearization.dfdu.cols();
  RequireShape(kContext, "jacobian", jacobian, n + k, n + k);
  jacobian.topLeftCorner(n, n) = linearization.dfdx;
  jacobian.topRightCorner(n, k) = linearization.dfdu;
  jacobian.bottomLeftCorner(k, n) = -alpha * linearization.feedback_gain;
  jacobian.bottomRightCorner(k, k).setZero();
  jacobian.bottomRightCorner(k, k).diagonal().setConstant(-alpha);
}

Matrix ClosedLoopJacobian(Predictor& predictor, const Equilibrium& equilibrium, double alpha,
                          double t) {
  RequirePositive("ClosedLoopJacobian", "alpha", alpha);
  const ClosedLoopLinearization linearization = LinearizeClosedLoop(predictor, equilibrium, t);
  const Eigen::Index size = linearization.dfdx.rows() + linearization.dfdu.cols();
  Matrix jacobian(size, size);
  AssembleClosedLoopJacobian(linearization, alpha, jacobian);
  return jacobian;
}

}  // namespace lookahead
