#pragma once
/// @file
/// The sampled-data loop at rest (the controller every h seconds, u held in between): its
/// one-sample map z_j -> z_{j+1}, x_{j+1} = flow of the plant over [t_j, t_j + h] with u_j
/// held, u_{j+1} = u_j + h phi(x_j, u_j), has at an equilibrium z* the exact Jacobian
///
///     M = [[Phi_h, Gamma_h], [h dphi/dx, I + h dphi/du]],
///
/// Phi_h = dx_{j+1}/dx_j and Gamma_h = dx_{j+1}/du_j the plant's sensitivities over the sample
/// (the loop integrator's exact discrete ones, or the exact flow: the matrix exponential of the
/// linearisation), and (dphi/dx, dphi/du) the bottom block row of the continuous loop's J =
/// DF(z*) (closed_loop_jacobian.h; at rest, r = g, so phi's derivative is -alpha G_u^{-1}
/// [G_x G_u]). For an LTI plant and the paper's law: Phi_h = e^{A h}, Gamma_h = int_0^h e^{A s}
/// ds B, dphi/dx = -alpha G_u^{-1} G_x, dphi/du = -alpha I. The loop is stable where rho(M) < 1.

#include <string>

#include "lookahead/analysis/closed_loop_stability.h"
#include "lookahead/analysis/equilibrium.h"
#include "lookahead/core/types.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// The plant's sensitivities over one sample at an equilibrium.
struct SampleFlow {
  Matrix transition;  ///< Phi_h = dx(t + h)/dx(t), n x n
  Matrix input_gain;  ///< Gamma_h = dx(t + h)/du, n x k
};

/// Phi_h and Gamma_h of `plant` at `equilibrium` over one sample h: with integrator
/// "continuous", the exact flow of the linearisation, exp([[A, B], [0, 0]] h) with A = df/dx,
/// B = df/du at the equilibrium (ComputeLtiFlow); with a fixed-step integrator name (euler,
/// rk4, odeint-rk4), that scheme's exact discrete sensitivities with step dt, a whole number of
/// steps per sample (MakeIntervalIntegrator); with an adaptive name, its variational equation
/// at its default tolerances.
/// @throws std::invalid_argument naming h or dt (not > 0), an unknown integrator, sizes.
SampleFlow PlantSampleFlow(const Plant& plant, const Equilibrium& equilibrium,
                           const std::string& integrator, double dt, double h);

/// M = [[Phi_h, Gamma_h], [h J_21, I + h J_22]] from the sample flow and J = DF(z*)
/// ((n + k) x (n + k), its bottom block row the law's derivative), written into map.
/// @throws std::invalid_argument on h <= 0 or inconsistent shapes.
void AssembleSampledLoopJacobian(const SampleFlow& flow, const MatrixConstRef& jacobian,
                                 double h, MatrixRef map);

/// rho(M(T, alpha)) of a sampled loop at rest as T and alpha vary: the plant's sample flow is
/// computed once (it depends on neither), the law's derivative comes from an analyzer's
/// J(T, alpha). The indicator of boundary searches (rho - 1) and of their growth rates.
class SampledLoopIndicator {
 public:
  /// @param plant the plant (its sample flow is computed here; not referenced after).
  /// @param equilibrium the rest point (x*, u*).
  /// @param integrator as PlantSampleFlow.
  /// @param dt as PlantSampleFlow.
  /// @param h the sample period, > 0.
  /// @throws as PlantSampleFlow.
  SampledLoopIndicator(const Plant& plant, const Equilibrium& equilibrium,
                       const std::string& integrator, double dt, double h);
  /// rho(M(T, alpha)). @throws as ClosedLoopStabilityAnalyzer::Jacobian and SpectralRadius.
  double SpectralRadius(ClosedLoopStabilityAnalyzer& analyzer, double T, double alpha);
  /// ln(rho(M)) / h, the deviation's growth per unit time (positive: unstable).
  double GrowthRate(ClosedLoopStabilityAnalyzer& analyzer, double T, double alpha);
  /// The sample period h.
  double sample_period() const { return h_; }
  /// M(T, alpha) of the last SpectralRadius or GrowthRate call.
  const Matrix& map() const { return map_; }

 private:
  double h_;
  SampleFlow flow_;
  Matrix map_;
};

}  // namespace lookahead
