#pragma once
/// @file
/// Stability of the simulated closed loop at an equilibrium as a function of the horizon T and
/// the speed-up alpha, for a given lookahead (integrator, steps, derivative method) and loop
/// discretisation: the object that boundary searches and stability maps evaluate.

#include <memory>
#include <string>

#include <Eigen/Eigenvalues>

#include "lookahead/analysis/closed_loop_jacobian.h"
#include "lookahead/analysis/discrete_step_jacobian.h"
#include "lookahead/analysis/equilibrium.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// The lookahead of the controller whose loop is analysed.
struct LookaheadSettings {
  IntegratorConfig integrator;  ///< as PredictorConfig::lookahead (default Euler, 100 steps: the paper's)
  /// "integrator", "finite-difference" or "analytic" (PredictorConfig::derivative_method).
  std::string derivative_method = "integrator";
};

/// Evaluates J(T, alpha) (closed_loop_jacobian.h), its eigenvalues and the stability indicator
/// of a loop discretisation. Caches: the linearisation K(T) for the last T (one Predictor and
/// one lookahead per new T), the eigenvalues for the last (T, alpha); so a sweep over alpha or
/// dt at fixed T costs one small eigenvalue problem per point (alpha) or none (dt), without
/// allocation.
///
/// Holds a Predictor and scratch: not thread-safe; use one per thread (Clone()).
class ClosedLoopStabilityAnalyzer {
 public:
  /// @param plant referenced: must outlive the analyzer.
  /// @param equilibrium the point analysed (FindEquilibrium), copied.
  /// @param lookahead the controller's lookahead.
  /// @throws std::invalid_argument on a bad lookahead setting or equilibrium size.
  ClosedLoopStabilityAnalyzer(const Plant& plant, Equilibrium equilibrium,
                              LookaheadSettings lookahead);

  /// A fresh analyzer with the same settings and empty caches.
  std::unique_ptr<ClosedLoopStabilityAnalyzer> Clone() const;

  /// J(T, alpha), (n + k) x (n + k); the reference is valid until the next call.
  /// @throws std::invalid_argument on T <= 0 or alpha <= 0; what LinearizeClosedLoop throws.
  const Matrix& Jacobian(double T, double alpha);
  /// The eigenvalues of J(T, alpha); valid until the next call. @throws as Jacobian.
  const ComplexVector& JacobianEigenvalues(double T, double alpha);
  /// max Re(lambda) of J(T, alpha): the continuous-loop indicator.
  double SpectralAbscissa(double T, double alpha);
  /// rho(R(dt J(T, alpha))), the spectral radius of one loop step (kContinuous: of the time-1
  /// flow). @throws as Jacobian and LoopSpectralRadius.
  double SpectralRadius(const LoopDiscretization& loop, double T, double alpha);
  /// StabilityIndicator(loop, eigenvalues of J(T, alpha)): < 0 stable.
  double Indicator(const LoopDiscretization& loop, double T, double alpha);
  /// GrowthRatePerUnitTime(loop, eigenvalues of J(T, alpha)).
  double GrowthRate(const LoopDiscretization& loop, double T, double alpha);

  /// The plant analysed.
  const Plant& plant() const { return plant_; }
  /// The equilibrium the loop is linearised at.
  const Equilibrium& equilibrium() const { return equilibrium_; }
  /// The controller's lookahead.
  const LookaheadSettings& lookahead() const { return lookahead_; }
  /// Number of lookahead linearisations computed (one per new T).
  long long linearizations() const { return linearizations_; }

 private:
  void Update(double T, double alpha);

  const Plant& plant_;
  Equilibrium equilibrium_;
  LookaheadSettings lookahead_;
  std::unique_ptr<Predictor> predictor_;
  ClosedLoopLinearization linearization_;
  Matrix jacobian_;
  Eigen::EigenSolver<Matrix> eigen_solver_;
  ComplexVector eigenvalues_;
  double cached_T_ = 0.0;      // 0: nothing cached (T > 0 always)
  double cached_alpha_ = 0.0;  // 0: no eigenvalues cached
  long long linearizations_ = 0;
};

}  // namespace lookahead
