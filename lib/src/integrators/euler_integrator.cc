#include "lookahead/integrators/euler_integrator.h"

namespace lookahead {

EulerIntegrator::EulerIntegrator(const FixedStepSettings& settings)
    : Integrator("euler"), settings_(settings) {
  ValidateFixedStepSettings(settings_);
}

std::unique_ptr<Integrator> EulerIntegrator::Clone() const {
  return std::make_unique<EulerIntegrator>(settings_);
}

void EulerIntegrator::Resize(Eigen::Index n, Eigen::Index k) {
  if (xdot_.size() == n && dfdu_.cols() == k) return;
  xdot_.resize(n);
  dfdx_.resize(n, n);
  dfdu_.resize(n, k);
  sensitivity_rate_.resize(n, n + k);
  sensitivity_.resize(n, n + k);
}

void EulerIntegrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                const VectorConstRef& u, VectorRef x) {
  Resize(x.size(), u.size());
  const FixedStepGrid grid(t0, t1, settings_);
  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    system.Dynamics(t, x, u, xdot_);
    x += (grid.time(i + 1) - t) * xdot_;
  }
  IntegratorStatistics& statistics = mutable_statistics();
  statistics.steps += steps;
  statistics.rhs_evaluations += steps;
}

void EulerIntegrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                                 const VectorConstRef& u, VectorRef x,
                                                 MatrixRef dx_dx0, MatrixRef dx_du) {
  const Eigen::Index n = x.size();
  const Eigen::Index k = u.size();
  Resize(n, k);
  const FixedStepGrid grid(t0, t1, settings_);
  const std::int64_t steps = grid.step_count();
  // W = [dx/dx0 | dx/du], W_0 = [I | 0]; W_{i+1} = W_i + h (df/dx W_i + [0 | df/du]).
  sensitivity_.leftCols(n).setIdentity();
  sensitivity_.rightCols(k).setZero();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    const double h = grid.time(i + 1) - t;
    system.Dynamics(t, x, u, xdot_);
    system.DynamicsJacobians(t, x, u, dfdx_, dfdu_);
    sensitivity_rate_.noalias() = dfdx_ * sensitivity_;
    sensitivity_rate_.rightCols(k) += dfdu_;
    x += h * xdot_;
    sensitivity_ += h * sensitivity_rate_;
  }
  dx_dx0 = sensitivity_.leftCols(n);
  dx_du = sensitivity_.rightCols(k);
  IntegratorStatistics& statistics = mutable_statistics();
  statistics.steps += steps;
  statistics.rhs_evaluations += steps;
  statistics.jacobian_evaluations += steps;
  statistics.sensitivity_rhs_evaluations += steps;
}

}  // namespace lookahead
