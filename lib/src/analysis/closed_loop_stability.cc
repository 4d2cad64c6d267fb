#include "lookahead/analysis/closed_loop_stability.h"

#include <utility>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr const char* kStabilityAnalyzerContext = "ClosedLoopStabilityAnalyzer";

}  // namespace

ClosedLoopStabilityAnalyzer::ClosedLoopStabilityAnalyzer(const Plant& plant,
                                                         Equilibrium equilibrium,
                                                         LookaheadSettings lookahead)
    : plant_(plant), equilibrium_(std::move(equilibrium)), lookahead_(std::move(lookahead)) {
  const int n = plant_.state_dimension();
  const int k = plant_.input_dimension();
  RequireDimension(kStabilityAnalyzerContext, "equilibrium.x", equilibrium_.x.size(), n);
  RequireDimension(kStabilityAnalyzerContext, "equilibrium.u", equilibrium_.u.size(), k);
  RequireFinite(kStabilityAnalyzerContext, "equilibrium.x", equilibrium_.x);
  RequireFinite(kStabilityAnalyzerContext, "equilibrium.u", equilibrium_.u);
  // Validate the lookahead once, with a placeholder horizon.
  PredictorConfig probe;
  probe.lookahead = lookahead_.integrator;
  probe.derivative_method = lookahead_.derivative_method;
  ValidatePredictorConfig(probe);
  jacobian_.resize(n + k, n + k);
  eigenvalues_.resize(n + k);
}

std::unique_ptr<ClosedLoopStabilityAnalyzer> ClosedLoopStabilityAnalyzer::Clone() const {
  return std::make_unique<ClosedLoopStabilityAnalyzer>(plant_, equilibrium_, lookahead_);
}

void ClosedLoopStabilityAnalyzer::Update(double T, double alpha) {
  RequirePositive(kStabilityAnalyzerContext, "T", T);
  RequirePositive(kStabilityAnalyzerContext, "alpha", alpha);
  if (T != cached_T_) {
    // A new horizon: a new predictor (the horizon is part of its configuration) and one
    // lookahead with sensitivities at the equilibrium.
    cached_T_ = 0.0;
    cached_alpha_ = 0.0;
    PredictorConfig config;
    config.horizon = T;
    config.lookahead = lookahead_.integrator;
    config.derivative_method = lookahead_.derivative_method;
    predictor_ = std::make_unique<Predictor>(plant_, config);
    linearization_ = LinearizeClosedLoop(*predictor_, equilibrium_);
    ++linearizations_;
    cached_T_ = T;
  }
  if (alpha != cached_alpha_) {
    cached_alpha_ = 0.0;
    AssembleClosedLoopJacobian(linearization_, alpha, jacobian_);
    if (!jacobian_.allFinite()) {
      throw SolverError("closed-loop-jacobian", "NON_FINITE_JACOBIAN", 0, 0.0, 0.0,
                        "ClosedLoopStabilityAnalyzer: J(T = " + FormatNumber(T) +
                            ", alpha = " + FormatNumber(alpha) + ") is not finite");
    }
    eigen_solver_.compute(jacobian_, /*computeEigenvectors=*/false);
    if (eigen_solver_.info() != Eigen::Success) {
      throw SolverError("eigen-real-schur", "NoConvergence",
                        static_cast<int>(eigen_solver_.info()), 0.0, 0.0,
                        "ClosedLoopStabilityAnalyzer: the QR iteration did not converge");
    }
    eigenvalues_ = eigen_solver_.eigenvalues();
    cached_alpha_ = alpha;
  }
}

const Matrix& ClosedLoopStabilityAnalyzer::Jacobian(double T, double alpha) {
  Update(T, alpha);
  return jacobian_;
}

const ComplexVector& ClosedLoopStabilityAnalyzer::JacobianEigenvalues(double T, double alpha) {
  Update(T, alpha);
  return eigenvalues_;
}

double ClosedLoopStabilityAnalyzer::SpectralAbscissa(double T, double alpha) {
  Update(T, alpha);
  return eigenvalues_.real().maxCoeff();
}

double ClosedLoopStabilityAnalyzer::SpectralRadius(const LoopDiscretization& loop, double T,
                                                   double alpha) {
  Update(T, alpha);
  return LoopSpectralRadius(loop, eigenvalues_);
}

double ClosedLoopStabilityAnalyzer::Indicator(const LoopDiscretization& loop, double T,
                                              double alpha) {
  Update(T, alpha);
  return StabilityIndicator(loop, eigenvalues_);
}

double ClosedLoopStabilityAnalyzer::GrowthRate(const LoopDiscretization& loop, double T,
                                               double alpha) {
  Update(T, alpha);
  return GrowthRatePerUnitTime(loop, eigenvalues_);
}

}  // namespace lookahead
