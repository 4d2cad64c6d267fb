#include "lookahead/analysis/lti_closed_form.h"

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "lookahead/analysis/spectral.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// Psi_T = (C Gamma_T)^{-1} from an already computed flow (shared by LtiReferenceGain and
// LtiClosedLoopMatrix so that the exponential is formed once).
Matrix ReferenceGainFromFlow(std::string_view context, const LtiPlant& plant,
                             const LtiFlow& flow) {
  const Eigen::Index k = plant.B().cols();
  const Eigen::Index p = plant.C().rows();
  if (p != k) {
    ThrowInvalidArgument(context, "plant output dimension p", std::to_string(p),
                         "equal to the input dimension k = " + std::to_string(k) +
                             " (C Gamma_T must be square)");
  }
  if (k == 0) return Matrix(0, 0);
  const Matrix output_gain = plant.C() * flow.input_gain;
  const Eigen::FullPivLU<Matrix> lu(output_gain);
  // Singular to working precision (the LAPACK xGESVX convention): when the reciprocal condition
  // number falls below k eps, the rounding of the k-term sums that form C Gamma_T (each at least
  // eps relative) can already move C Gamma_T onto a singular matrix, so its inverse carries no
  // correct digit. FullPivLU's own rank test catches exact zeros, the rcond test the rest; the
  // negated comparison also refuses a NaN estimate.
  const double singular_threshold = static_cast<double>(k) * kEpsilon;
  const double rcond = lu.isInvertible() ? lu.rcond() : 0.0;
  if (!(rcond >= singular_threshold)) {
    ThrowInvalidArgument(context, "rcond(C Gamma_T)", FormatNumber(rcond),
                         ">= " + FormatNumber(singular_threshold) +
                             " (C Gamma_T nonsingular; the plant is not invertible at this T)");
  }
  return lu.inverse();
}

}  // namespace

LtiPrediction PredictLti(const LtiPlant& plant, const VectorConstRef& x, const VectorConstRef& u,
                         double T) {
  constexpr const char* kContext = "PredictLti";
  RequirePositive(kContext, "T", T);
  RequireDimension(kContext, "x", x.size(), plant.A().rows());
  RequireDimension(kContext, "u", u.size(), plant.B().cols());
  RequireFinite(kContext, "x", x);
  RequireFinite(kContext, "u", u);
  const LtiFlow flow = ComputeLtiFlow(plant, T);
  LtiPrediction prediction;
  // g(u) = C (e^{AT} x + Gamma_T u + gamma_T), dg/du = C Gamma_T, dg/dx = C e^{AT}.
  prediction.dg_du = plant.C() * flow.input_gain;
  prediction.dg_dx = plant.C() * flow.transition;
  prediction.g = prediction.dg_dx * x + plant.C() * flow.offset;
  if (u.size() > 0) prediction.g.noalias() += prediction.dg_du * u;
  return prediction;
}

Matrix LtiReferenceGain(const LtiPlant& plant, double T) {
  constexpr const char* kContext = "LtiReferenceGain";
  RequirePositive(kContext, "T", T);
  return ReferenceGainFromFlow(kContext, plant, ComputeLtiFlow(plant, T));
}

Matrix LtiClosedLoopMatrix(const LtiPlant& plant, double T, double alpha) {
  constexpr const char* kContext = "LtiClosedLoopMatrix";
  RequirePositive(kContext, "T", T);
  RequirePositive(kContext, "alpha", alpha);
  const LtiFlow flow = ComputeLtiFlow(plant, T);
  const Matrix psi = ReferenceGainFromFlow(kContext, plant, flow);
  const Eigen::Index n = plant.A().rows();
  const Eigen::Index k = plant.B().cols();
  // Closed loop of x' = A x + B u and u' = alpha (Psi_T (r - C e^{AT} x) - u) (Eq. 19 sped up),
  // with r = 0: Phi_T = [[A, B], [-alpha Psi_T C e^{AT}, -alpha I]].
  Matrix phi(n + k, n + k);
  phi.topLeftCorner(n, n) = plant.A();
  phi.topRightCorner(n, k) = plant.B();
  phi.bottomLeftCorner(k, n) = -alpha * psi * plant.C() * flow.transition;
  phi.bottomRightCorner(k, k) = -alpha * Matrix::Identity(k, k);
  return phi;
}

double SpectralAbscissa(const MatrixConstRef& M) {
  constexpr const char* kContext = "SpectralAbscissa";
  if (M.rows() < 1) ThrowInvalidArgument(kContext, "M rows", std::to_string(M.rows()), ">= 1");
  RequireShape(kContext, "M", M, M.rows(), M.rows());
  RequireFinite(kContext, "M", M);
  return Eigenvalues(M).real().maxCoeff();  // real Schur form; one EigenSolver instance
}

bool IsHurwitz(const MatrixConstRef& M, double margin) {
  RequireFinite("IsHurwitz", "margin", margin);
  return SpectralAbscissa(M) < -margin;
}

}  // namespace lookahead
