#include "lookahead/integrators/euler_integrator.h"

#include "fixed_size_dispatch.h"

namespace lookahead {
namespace {

// x_{i+1} = x_i + h f(t_i, x_i, u) over the grid. State and Rate are fixed-size vectors for
// small systems (the fast path) or the caller's dynamic storage.
template <class State, class Rate>
void EulerSteps(const OdeSystem& system, const FixedStepGrid& grid, const VectorConstRef& u,
                State& x, Rate& xdot) {
  const VectorConstRef x_view(x);  // built once (see EulerSensitivitySteps)
  VectorRef xdot_view(xdot);
  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    system.Dynamics(t, x_view, u, xdot_view);
    x += (grid.time(i + 1) - t) * xdot;
  }
}

// W = [dx/dx0 | dx/du], W_0 = [I | 0]; W_{i+1} = W_i + h (df/dx W_i + [0 | df/du]), with the
// state and its Jacobians from one DynamicsAndJacobians per step. The types are fixed-size for
// small systems or the integrator's dynamic scratch.
template <class State, class Rate, class JacobianX, class JacobianU, class Sensitivity>
void EulerSensitivitySteps(const OdeSystem& system, const FixedStepGrid& grid,
                           const VectorConstRef& u, State& x, Rate& xdot, JacobianX& dfdx,
                           JacobianU& dfdu, Sensitivity& sensitivity,
                           Sensitivity& sensitivity_rate) {
  constexpr int kInputs = JacobianU::ColsAtCompileTime;
  const Eigen::Index n = x.size();
  const Eigen::Index k = u.size();
  sensitivity.leftCols(n).setIdentity();
  sensitivity.rightCols(k).setZero();
  // Views built once: converting fixed-size storage to the Ref parameters on every call would
  // construct (and destroy) a temporary per step.
  const VectorConstRef x_view(x);
  VectorRef xdot_view(xdot);
  MatrixRef dfdx_view(dfdx);
  MatrixRef dfdu_view(dfdu);
  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    const double h = grid.time(i + 1) - t;
    system.DynamicsAndJacobians(t, x_view, u, xdot_view, dfdx_view, dfdu_view);
    sensitivity_rate.noalias() = dfdx * sensitivity;
    sensitivity_rate.template rightCols<kInputs>(k) += dfdu;
    x += h * xdot;
    sensitivity += h * sensitivity_rate;
  }
}

}  // namespace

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
  const FixedStepGrid grid(t0, t1, settings_);
  const bool fixed_size = internal::DispatchStateSize(x.size(), [&](auto state_size) {
    constexpr int kN = decltype(state_size)::value;
    Eigen::Matrix<double, kN, 1> state = x;
    Eigen::Matrix<double, kN, 1> rate;
    EulerSteps(system, grid, u, state, rate);
    x = state;
  });
  if (!fixed_size) {
    Resize(x.size(), u.size());
    EulerSteps(system, grid, u, x, xdot_);
  }
  const std::int64_t steps = grid.step_count();
  IntegratorStatistics& statistics = mutable_statistics();
  statistics.steps += steps;
  statistics.rhs_evaluations += steps;
}

void EulerIntegrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                                 const VectorConstRef& u, VectorRef x,
                                                 MatrixRef dx_dx0, MatrixRef dx_du) {
  const Eigen::Index n = x.size();
  const Eigen::Index k = u.size();
  const FixedStepGrid grid(t0, t1, settings_);
  const bool fixed_size =
      internal::DispatchStateAndInputSize(n, k, [&](auto state_size, auto input_size) {
        constexpr int kN = decltype(state_size)::value;
        constexpr int kK = decltype(input_size)::value;
        Eigen::Matrix<double, kN, 1> state = x;
        Eigen::Matrix<double, kN, 1> rate;
        Eigen::Matrix<double, kN, kN> dfdx;
        Eigen::Matrix<double, kN, kK> dfdu;
        Eigen::Matrix<double, kN, kN + kK> sensitivity;
        Eigen::Matrix<double, kN, kN + kK> sensitivity_rate;
        EulerSensitivitySteps(system, grid, u, state, rate, dfdx, dfdu, sensitivity,
                              sensitivity_rate);
        x = state;
        dx_dx0 = sensitivity.template leftCols<kN>();
        dx_du = sensitivity.template rightCols<kK>();
      });
  if (!fixed_size) {
    Resize(n, k);
    EulerSensitivitySteps(system, grid, u, x, xdot_, dfdx_, dfdu_, sensitivity_,
                          sensitivity_rate_);
    dx_dx0 = sensitivity_.leftCols(n);
    dx_du = sensitivity_.rightCols(k);
  }
  const std::int64_t steps = grid.step_count();
  IntegratorStatistics& statistics = mutable_statistics();
  statistics.steps += steps;
  statistics.rhs_evaluations += steps;
  statistics.jacobian_evaluations += steps;
  statistics.sensitivity_rhs_evaluations += steps;
}

}  // namespace lookahead
