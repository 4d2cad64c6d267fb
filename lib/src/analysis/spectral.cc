#include "lookahead/analysis/spectral.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

void RequireEigenvalues(const char* context, const LoopDiscretization& loop,
                        const ComplexVector& eigenvalues) {
  if (eigenvalues.size() < 1) {
    ThrowInvalidArgument(context, "eigenvalues size", std::to_string(eigenvalues.size()), ">= 1");
  }
  if (loop.scheme != LoopScheme::kContinuous) RequirePositive(context, "loop.dt", loop.dt);
}

// ln |R(z)|, accurate when R(z) is close to 1 (small dt): with R(z) = 1 + w,
// |R|^2 = 1 + 2 Re w + |w|^2, so ln |R| = log1p(2 Re w + |w|^2) / 2 without cancellation.
double LogAbsStabilityFunction(LoopScheme scheme, std::complex<double> z) {
  if (scheme == LoopScheme::kContinuous) return z.real();
  // w = R(z) - 1 formed without adding 1: z (Euler), z (1 + z/2 + z^2/6 + z^3/24) (RK4).
  const std::complex<double> w =
      scheme == LoopScheme::kEuler ? z : z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)));
  return 0.5 * std::log1p(2.0 * w.real() + std::norm(w));
}

// max_i ln |R(dt lambda_i)|.
double MaxLogAbs(const LoopDiscretization& loop, const ComplexVector& eigenvalues) {
  const double dt = loop.scheme == LoopScheme::kContinuous ? 1.0 : loop.dt;
  double result = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
    result = std::max(result, LogAbsStabilityFunction(loop.scheme, dt * eigenvalues(i)));
  }
  return result;
}

}  // namespace

ComplexVector Eigenvalues(const MatrixConstRef& M) {
  constexpr const char* kContext = "Eigenvalues";
  if (M.rows() < 1) ThrowInvalidArgument(kContext, "M rows", std::to_string(M.rows()), ">= 1");
  RequireShape(kContext, "M", M, M.rows(), M.rows());
  RequireFinite(kContext, "M", M);
  const Eigen::EigenSolver<Matrix> solver(M, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw SolverError("eigen-real-schur", "NoConvergence", static_cast<int>(solver.info()), 0.0,
                      0.0, "Eigenvalues: the QR iteration did not converge");
  }
  return solver.eigenvalues();
}

double SpectralRadius(const MatrixConstRef& M) { return Eigenvalues(M).cwiseAbs().maxCoeff(); }

double LoopSpectralRadius(const LoopDiscretization& loop, const ComplexVector& eigenvalues) {
  RequireEigenvalues("LoopSpectralRadius", loop, eigenvalues);
  return std::exp(MaxLogAbs(loop, eigenvalues));
}

double StabilityIndicator(const LoopDiscretization& loop, const ComplexVector& eigenvalues) {
  RequireEigenvalues("StabilityIndicator", loop, eigenvalues);
  if (loop.scheme == LoopScheme::kContinuous) return eigenvalues.real().maxCoeff();
  // rho - 1 = expm1(ln rho), accurate when rho is close to 1.
  return std::expm1(MaxLogAbs(loop, eigenvalues));
}

double GrowthRatePerUnitTime(const LoopDiscretization& loop, const ComplexVector& eigenvalues) {
  RequireEigenvalues("GrowthRatePerUnitTime", loop, eigenvalues);
  if (loop.scheme == LoopScheme::kContinuous) return eigenvalues.real().maxCoeff();
  return MaxLogAbs(loop, eigenvalues) / loop.dt;
}

}  // namespace lookahead
