#include "lookahead/systems/lti_plant.h"

#include <random>
#include <utility>

#include "lookahead/core/validation.h"

namespace lookahead {

LtiPlant::LtiPlant(Matrix A, Matrix B, Matrix C, std::string name)
    : LtiPlant(A, B, C, Vector::Zero(A.rows()), std::move(name)) {}

LtiPlant::LtiPlant(Matrix A, Matrix B, Matrix C, Vector d, std::string name)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), d_(std::move(d)),
      name_(std::move(name)) {
  constexpr const char* kContext = "LtiPlant";
  const Eigen::Index n = A_.rows();
  if (n < 1) ThrowInvalidArgument(kContext, "A rows", std::to_string(n), ">= 1");
  RequireShape(kContext, "A", A_, n, n);
  if (B_.rows() != n) RequireShape(kContext, "B", B_, n, B_.cols());
  if (C_.cols() != n) RequireShape(kContext, "C", C_, C_.rows(), n);
  RequireDimension(kContext, "d", d_.size(), n);
  RequireFinite(kContext, "A", A_);
  RequireFinite(kContext, "B", B_);
  RequireFinite(kContext, "C", C_);
  RequireFinite(kContext, "d", d_);
}

void LtiPlant::Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                        VectorRef xdot) const {
  xdot.noalias() = A_ * x;
  if (B_.cols() > 0) xdot.noalias() += B_ * u;
  xdot += d_;
}

void LtiPlant::DynamicsJacobians(double /*t*/, const VectorConstRef& /*x*/,
                                 const VectorConstRef& /*u*/, MatrixRef dfdx,
                                 MatrixRef dfdu) const {
  dfdx = A_;
  dfdu = B_;
}

void LtiPlant::DynamicsAndJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                                    VectorRef xdot, MatrixRef dfdx, MatrixRef dfdu) const {
  Dynamics(t, x, u, xdot);
  dfdx = A_;
  dfdu = B_;
}

void LtiPlant::Output(const VectorConstRef& x, VectorRef y) const { y.noalias() = C_ * x; }

void LtiPlant::OutputJacobian(const VectorConstRef& /*x*/, MatrixRef dhdx) const { dhdx = C_; }

void LtiPlant::DynamicsSecondDerivatives(double /*t*/, const VectorConstRef& /*x*/,
                                         const VectorConstRef& /*u*/, MatrixRef d2f) const {
  d2f.setZero();
}

void LtiPlant::OutputSecondDerivatives(const VectorConstRef& /*x*/, MatrixRef d2h) const {
  d2h.setZero();
}

LtiPlant MakePositionWithDrag(double a, double ramp_slope) {
  RequireFinite("MakePositionWithDrag", "a", a);
  RequireFinite("MakePositionWithDrag", "ramp_slope", ramp_slope);
  Matrix A(2, 2);
  A << 0.0, 1.0, 0.0, a;
  Matrix B(2, 1);
  B << 0.0, 1.0;
  Matrix C(1, 2);
  C << 1.0, 0.0;
  Vector d(2);
  d << -ramp_slope, 0.0;
  return LtiPlant(A, B, C, d, "position-with-drag");
}

LtiPlant MakeSingleIntegrator(int dimension) {
  if (dimension < 1) {
    ThrowInvalidArgument("MakeSingleIntegrator", "dimension", std::to_string(dimension), ">= 1");
  }
  const Matrix zero = Matrix::Zero(dimension, dimension);
  const Matrix identity = Matrix::Identity(dimension, dimension);
  return LtiPlant(zero, identity, identity, Vector::Zero(dimension), "single-integrator");
}

LtiPlant MakeRandomStableLti(int n, int k, unsigned seed) {
  constexpr const char* kContext = "MakeRandomStableLti";
  if (n < 1) ThrowInvalidArgument(kContext, "n", std::to_string(n), ">= 1");
  if (k < 1 || k > n) {
    ThrowInvalidArgument(kContext, "k", std::to_string(k), "in [1, n = " + std::to_string(n) + "]");
  }
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> decay(0.5, 3.0);
  auto random_matrix = [&](Eigen::Index rows, Eigen::Index cols) {
    Matrix m(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = normal(generator);
    return m;
  };
  // Real block-diagonal D with eigenvalues -decay +- i omega in 2x2 blocks, then an orthogonal
  // similarity: the spectrum (real parts in [-3, -0.5]) survives, the matrix is dense.
  Matrix D = Matrix::Zero(n, n);
  int i = 0;
  for (; i + 1 < n; i += 2) {
    const double sigma = decay(generator);
    const double omega = normal(generator);
    D(i, i) = -sigma;
    D(i + 1, i + 1) = -sigma;
    D(i, i + 1) = omega;
    D(i + 1, i) = -omega;
  }
  if (i < n) D(i, i) = -decay(generator);
  const Eigen::HouseholderQR<Matrix> qr(random_matrix(n, n));
  const Matrix Q = qr.householderQ();
  const Matrix A = Q * D * Q.transpose();
  // C is drawn before B, in two statements: the order of a call's arguments is unspecified, and
  // this is the order every published result of a seed was computed with (GCC's).
  const Matrix C = random_matrix(k, n);
  const Matrix B = random_matrix(n, k);
  return LtiPlant(A, B, C, Vector::Zero(n), "random-stable-lti");
}

}  // namespace lookahead
