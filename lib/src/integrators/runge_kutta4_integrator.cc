#include "lookahead/integrators/runge_kutta4_integrator.h"

namespace lookahead {

RungeKutta4Integrator::RungeKutta4Integrator(const FixedStepSettings& settings)
    : Integrator("rk4"), settings_(settings) {
  ValidateFixedStepSettings(settings_);
}

std::unique_ptr<Integrator> RungeKutta4Integrator::Clone() const {
  return std::make_unique<RungeKutta4Integrator>(settings_);
}

void RungeKutta4Integrator::Resize(Eigen::Index n, Eigen::Index k) {
  if (stage_state_.size() == n && dfdu_.cols() == k) return;
  stage_state_.resize(n);
  k1_.resize(n);
  k2_.resize(n);
  k3_.resize(n);
  k4_.resize(n);
  dfdx_.resize(n, n);
  dfdu_.resize(n, k);
  sensitivity_.resize(n, n + k);
  stage_sensitivity_.resize(n, n + k);
  K1_.resize(n, n + k);
  K2_.resize(n, n + k);
  K3_.resize(n, n + k);
  K4_.resize(n, n + k);
}

void RungeKutta4Integrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                      const VectorConstRef& u, VectorRef x) {
  Resize(x.size(), u.size());
  const FixedStepGrid grid(t0, t1, settings_);
  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    const double h = grid.time(i + 1) - t;
    const double half = 0.5 * h;
    system.Dynamics(t, x, u, k1_);
    stage_state_ = x + half * k1_;
    system.Dynamics(t + half, stage_state_, u, k2_);
    stage_state_ = x + half * k2_;
    system.Dynamics(t + half, stage_state_, u, k3_);
    stage_state_ = x + h * k3_;
    system.Dynamics(t + h, stage_state_, u, k4_);
    x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  }
  IntegratorStatistics& statistics = mutable_statistics();
  statistics.steps += steps;
  statistics.rhs_evaluations += 4 * steps;
}

void RungeKutta4Integrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                       double t1, const VectorConstRef& u,
                                                       VectorRef x, MatrixRef dx_dx0,
                                                       MatrixRef dx_du) {
  const Eigen::Index n = x.size();
  const Eigen::Index k = u.size();
  Resize(n, k);
  const FixedStepGrid grid(t0, t1, settings_);
  const std::int64_t steps = grid.step_count();
  sensitivity_.leftCols(n).setIdentity();
  sensitivity_.rightCols(k).setZero();

  // Stage j of the variational equation: K_j = df/dx(X_j) W_j + [0 | df/du(X_j)], where X_j and
  // W_j are the stage state and stage sensitivity built with the same tableau as the state.
  auto stage = [&](double t, const VectorConstRef& state, const MatrixConstRef& w, VectorRef k_out,
                   MatrixRef K_out) {
    system.Dynamics(t, state, u, k_out);
    system.DynamicsJacobians(t, state, u, dfdx_, dfdu_);
    K_out.noalias() = dfdx_ * w;
    K_out.rightCols(k) += dfdu_;
  };

  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    const double h = grid.time(i + 1) - t;
    const double half = 0.5 * h;
    stage(t, x, sensitivity_, k1_, K1_);
    stage_state_ = x + half * k1_;
    stage_sensitivity_ = sensitivity_ + half * K1_;
    stage(t + half, stage_state_, stage_sensitivity_, k2_, K2_);
    stage_state_ = x + half * k2_;
    stage_sensitivity_ = sensitivity_ + half * K2_;
    stage(t + half, stage_state_, stage_sensitivity_, k3_, K3_);
    stage_state_ = x + h * k3_;
    stage_sensitivity_ = sensitivity_ + h * K3_;
    stage(t + h, stage_state_, stage_sensitivity_, k4_, K4_);
    x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    sensitivity_ += (h / 6.0) * (K1_ + 2.0 * K2_ + 2.0 * K3_ + K4_);
  }
  dx_dx0 = sensitivity_.leftCols(n);
  dx_du = sensitivity_.rightCols(k);
  IntegratorStatistics& statistics = mutable_statistics();
  statistics.steps += steps;
  statistics.rhs_evaluations += 4 * steps;
  statistics.jacobian_evaluations += 4 * steps;
  statistics.sensitivity_rhs_evaluations += 4 * steps;
}

}  // namespace lookahead
