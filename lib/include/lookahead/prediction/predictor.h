#pragma once
/// @file
/// The lookahead prediction of paper Eqs. 13-14: from the measured state x at time t, simulate
/// the plant over [t, t + T] with the input held at u and return g(u) = h(xi(t + T)) with its
/// Jacobians dg/du (the controller's) and dg/dx (the stability analysis').

#include <memory>
#include <optional>
#include <string>

#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/prediction/derivative_method.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// Settings of a Predictor.
struct PredictorConfig {
  double horizon = 1.0;           ///< the lookahead horizon T > 0
  /// The lookahead integrator (default Euler, 100 steps: the paper's). A fixed-step step_size h becomes the
  /// step count T / h (rounded to the nearest integer within 64 eps, else up), so that every
  /// prediction over [t, t + T] takes the same steps whatever the rounding of t + T.
  IntegratorConfig lookahead;
  /// "integrator", "finite-difference" or "analytic" (see DerivativeMethod).
  std::string derivative_method = "integrator";
  /// finite-difference only: the relative step r of the central differences, h_j =
  /// r max(1, |z_j|); unset: r = cbrt(eps) ~ 6e-6, right for a g exact to rounding (a
  /// fixed-step lookahead). On an adaptive lookahead g carries its tolerance's error, which
  /// can jump with the steps the solver picks, so the quotient's error can reach rtol / r
  /// (measured: dg/du 40-200 times worse than the solver's own sensitivities). There,
  /// prefer "integrator"; if differences are wanted, a step near sqrt(rtol) balances that noise
  /// against the O(r^2) truncation error.
  /// Must be finite and > 0, and is refused with another method (it would not be read).
  std::optional<double> finite_difference_step;
};

/// Checks horizon > 0, the lookahead IntegratorConfig (a fixed step_size must be <= horizon)
/// and the derivative method's name.
/// @throws std::invalid_argument naming the bad field and its value.
void ValidatePredictorConfig(const PredictorConfig& config);

/// One prediction: g (p), dg/du (p x k), dg/dx (p x n).
struct Prediction {
  /// g(u), the output predicted at t + T, size p.
  Vector g;
  /// dg/du, p x k.
  Matrix dg_du;
  /// dg/dx, p x n (NaN when not asked for).
  Matrix dg_dx;
};

/// Computes g(u) = h(phi(x, t; u, t + T)) and its Jacobians with one of three strategies:
/// - integrator: one AdvanceWithSensitivities of the lookahead integrator; dg/du = dh/dx dx/du,
///   dg/dx = dh/dx dx/dx0 (exact derivative of a fixed-step map, variational equation for
///   adaptive schemes). No allocation per call: all scratch is sized in the constructor.
/// - finite-difference: central differences of g (each an Advance without sensitivities), step
///   h_j = r max(1, |z_j|) with r = PredictorConfig::finite_difference_step, default cbrt(eps)
///   (CentralDifferenceStep); 2k + 1 lookaheads, 2n more for dg/dx. A poor choice on an
///   adaptive lookahead (see finite_difference_step).
/// - analytic: the LTI closed form g = C (e^{AT} x + Gamma_T u + gamma_T) (Eqs. 17-18), with
///   the exponential formed once in the constructor (T is fixed).
///
/// Holds scratch, so it is not thread-safe: one Predictor per thread.
class Predictor {
 public:
  /// @param plant the plant model; referenced, not copied: it must outlive the predictor.
  /// @param config horizon, lookahead integrator and derivative method.
  /// @throws std::invalid_argument as ValidatePredictorConfig; when the plant is not square
  ///   (output dimension p != input dimension k, the controller inverts dg/du) or has k = 0;
  ///   for derivative_method = analytic on a plant that is not an LtiPlant.
  Predictor(const Plant& plant, const PredictorConfig& config);

  /// Predicts at (t, x, u). The returned reference points at internal buffers, overwritten by
  /// the next call.
  /// @param with_state_jacobian when false, dg/dx is not computed and holds NaN (saves 2n
  ///   lookaheads for finite-difference; the controller does not need it).
  /// @throws std::invalid_argument when x or u has the wrong size or is not finite (through the
  ///   lookahead integrator); SolverError when an adaptive lookahead fails.
  /// @param t the time the lookahead starts at (the loop time).
  /// @param x the state, size n.
  /// @param u the input held over [t, t + T], size k.
  const Prediction& Predict(double t, const VectorConstRef& x, const VectorConstRef& u,
                            bool with_state_jacobian = true);

  /// The plant model it predicts.
  const Plant& plant() const { return plant_; }
  /// The horizon T, > 0.
  double horizon() const { return config_.horizon; }
  /// How dg/du and dg/dx are computed.
  DerivativeMethod derivative_method() const { return method_; }
  /// The settings it was built with.
  const PredictorConfig& config() const { return config_; }

  /// The lookahead integrator's counters (zero for the analytic method, which does not use it).
  const IntegratorStatistics& lookahead_statistics() const { return integrator_->statistics(); }
  /// Sets the lookahead integrator's counters back to zero.
  void ResetLookaheadStatistics() { integrator_->ResetStatistics(); }

 private:
  // g at (t, x, u) into g, by one Advance (no sensitivities).
  void PredictValue(double t, const VectorConstRef& x, const VectorConstRef& u, VectorRef g);
  void PredictIntegrator(double t, const VectorConstRef& x, const VectorConstRef& u,
                         bool with_state_jacobian);
  // The central-difference step at coordinate value z (finite_difference_step or the default).
  double DifferenceStep(double z) const;
  void PredictFiniteDifference(double t, const VectorConstRef& x, const VectorConstRef& u,
                               bool with_state_jacobian);
  void PredictAnalytic(const VectorConstRef& x, const VectorConstRef& u);

  const Plant& plant_;
  PredictorConfig config_;
  DerivativeMethod method_;
  std::unique_ptr<Integrator> integrator_;
  Prediction prediction_;
  // Scratch, sized in the constructor.
  Vector xi_;          // n: the lookahead state
  Matrix dx_dx0_;      // n x n
  Matrix dx_du_;       // n x k
  Matrix dh_dx_;       // p x n
  Vector x_perturbed_; // n
  Vector u_perturbed_; // k
  Vector g_plus_;      // p
  Vector g_minus_;     // p
  // Analytic method: C e^{AT}, C Gamma_T and C gamma_T.
  Matrix output_transition_;
  Matrix output_input_gain_;
  Vector output_offset_;
};

}  // namespace lookahead
