#pragma once
/// @file
/// The closed loop's linearisation anywhere along a run, not only at rest. With z = (x, u) the
/// loop is z' = F(t, z) = (f(x, u), phi(t, x, u)) (continuous) or z_{j+1} = Phi_j(z_j) (the
/// simulated loop: its loop integrator and step, or one sample of the sampled-data loop). The
/// paper's law phi = alpha(t) G_u^{-1} e, e = r(t_r) - g(x, u) (t_r = t + T, or t with the
/// preview r(t)), has, off the rest point where e != 0,
///
///     dphi/dz = -alpha G_u^{-1} (G_z + Q),   Q[:, a] = (dG_u/dz_a) w,   w = G_u^{-1} e,
///
/// G_z = [G_x G_u] = dh/dx [S_x S_u], and dG_u/dz_a the second derivatives of
/// g = h(xi(t + T)): Hess g_i = sum_c dh_i/dx_c Hess xi_c + S^T Hess h_i S. Then
///
///     DF = [[f_x, f_u], [dphi/dx, dphi/du]],
///     euler loop  DPhi = I + dt DF,   rk4 loop  the chain rule through its four stages,
///     sampled     DPhi = [[Phi_h, Gamma_h], [h dphi/dx, I + h dphi/du]]
///
/// (Phi_h, Gamma_h the loop integrator's sensitivities of the plant over the sample, u held).
/// f and its Jacobians are the simulated plant's, g the model's (model mismatch included).
///
/// How the second derivatives of g are computed:
/// - exact for a fixed-step lookahead (`euler`, `rk4`) on a model with
///   Plant::has_second_derivatives(), with derivative method `integrator` or
///   `finite-difference`: SecondOrderSensitivityIntegrator (the derivative of the discrete
///   lookahead map). With `finite-difference` the controller's G_u differs from the exact one
///   by its difference error (~1e-10), which the linearisation does not follow;
/// - otherwise (an adaptive or odeint lookahead, the `analytic` LTI method, a plant without
///   second derivatives): central differences of the predictor's own G_u in each z_a, step
///   h_a = r max(1, |z_a|) with r = cbrt(eps) ~ 6e-6 when G_u is exact to rounding (fixed-step
///   and analytic lookaheads; error ~ eps^(2/3) ~ 4e-11 relative) and r = cbrt(rtol) for an
///   adaptive lookahead, whose G_u carries its tolerance's error (error ~ rtol^(2/3) relative).
///   second_derivative_step() gives r, exact_second_derivatives() which route is taken.
///
/// Refused by name (std::invalid_argument): the feed-forward law (`law = feedforward`), the
/// integral-CBF input limits, Newton steps other than `lu`, measurement noise and input delay
/// (their loops are not the map above), and, for Step, a plain loop integrator other than
/// euler, rk4 or odeint-rk4 (an adaptive loop has no fixed step map: use Rate's DF).
///
/// Holds scratch (a predictor, integrators): one object per thread. Allocates nothing per call
/// on the exact route once constructed.

#include <memory>

#include <Eigen/LU>

#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/prediction/second_order_sensitivities.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// F, DF and one loop step with its Jacobian, for a tracking case (see the file's description).
class TrackingLinearization {
 public:
  /// @throws InvalidClosedLoopCase as ValidateClosedLoopCase; std::invalid_argument naming the
  ///   refused setting and its value (see the file's description).
  explicit TrackingLinearization(const ClosedLoopCase& spec);
  ~TrackingLinearization();
  TrackingLinearization(const TrackingLinearization&) = delete;
  TrackingLinearization& operator=(const TrackingLinearization&) = delete;

  /// n + k, the size of z.
  int dimension() const { return n_ + k_; }
  /// n, the plant's state dimension.
  int state_dimension() const { return n_; }
  /// The step of Step: the sample period in sampled-data mode, else the loop step dt.
  double step() const { return step_; }
  /// True in sampled-data mode (Step is one sample).
  bool sampled() const { return sampled_; }
  /// True when g's second derivatives are the exact ones of the lookahead map.
  bool exact_second_derivatives() const { return exact_; }
  /// The relative difference step r of the other route (0 on the exact route).
  double second_derivative_step() const { return difference_step_; }

  /// F(t, z) into rate and DF(t, z) into jacobian ((n + k) x (n + k)).
  /// @throws SingularJacobianError when G_u is singular (reciprocal condition below 1e-14);
  ///   what the lookahead throws.
  void Rate(double t, const VectorConstRef& z, VectorRef rate, MatrixRef jacobian);

  /// One step of the loop from (t, z): z_next = Phi(z) and DPhi(z) into jacobian.
  /// @throws std::invalid_argument for a plain loop whose integrator has no step map; as Rate.
  void Step(double t, const VectorConstRef& z, VectorRef z_next, MatrixRef jacobian);

 private:
  // phi(t, x, u) into phi_ and dphi/dz into dphi_ (k x (n + k)).
  void LawDerivatives(double t, const VectorConstRef& x, const VectorConstRef& u);
  void ExactGDerivatives(double t, const VectorConstRef& x, const VectorConstRef& u);
  void DifferencedGDerivatives(double t, const VectorConstRef& x, const VectorConstRef& u);
  void SolveLaw(double t);

  ClosedLoopCase spec_;
  const Plant* plant_;
  const Plant* model_;
  int n_, k_, p_;
  bool sampled_ = false;
  bool exact_ = false;
  bool rk4_loop_ = false;
  double step_ = 0.0;
  double difference_step_ = 0.0;
  FixedStepSettings lookahead_grid_;
  std::unique_ptr<SecondOrderSensitivityIntegrator> second_;
  std::unique_ptr<Predictor> predictor_;
  std::unique_ptr<Integrator> sample_integrator_;
  SecondOrderSensitivities lookahead_;
  Vector g_, e_, w_, r_, phi_, f_, x_pert_, u_pert_, stage_, slope_, k_sum_;
  Matrix hx_, hh_, s_, gz_, hg_, hs_, q_, dphi_, fx_, fu_, gu_plus_;
  Matrix df_, stage_jacobian_, dk_sum_, dstage_, dk_;
  Eigen::PartialPivLU<Matrix> lu_;
};

}  // namespace lookahead
