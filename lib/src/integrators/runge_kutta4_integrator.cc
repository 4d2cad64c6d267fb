#include "lookahead/integrators/runge_kutta4_integrator.h"

#include "fixed_size_dispatch.h"

namespace lookahead {
namespace {

// Stage storage of one RK4 step: fixed-size for small systems (the fast path, on the stack) or
// references to the integrator's dynamic scratch.
template <class StageVector>
struct StateStages {
  StageVector& stage_state;
  StageVector& k1;
  StageVector& k2;
  StageVector& k3;
  StageVector& k4;
};

template <class JacobianX, class JacobianU, class SensitivityMatrix>
struct SensitivityStages {
  JacobianX& dfdx;
  JacobianU& dfdu;
  SensitivityMatrix& sensitivity;
  SensitivityMatrix& stage_sensitivity;
  SensitivityMatrix& K1;
  SensitivityMatrix& K2;
  SensitivityMatrix& K3;
  SensitivityMatrix& K4;
};

template <class State, class StageVector>
void Rk4Steps(const OdeSystem& system, const FixedStepGrid& grid, const VectorConstRef& u,
              State& x, StateStages<StageVector> s) {
  // Views built once: converting fixed-size storage to the Ref parameters on every call would
  // construct (and destroy) a temporary per stage.
  const VectorConstRef x_view(x);
  const VectorConstRef stage_view(s.stage_state);
  VectorRef k1(s.k1), k2(s.k2), k3(s.k3), k4(s.k4);
  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    const double h = grid.time(i + 1) - t;
    const double half = 0.5 * h;
    system.Dynamics(t, x_view, u, k1);
    s.stage_state = x + half * s.k1;
    system.Dynamics(t + half, stage_view, u, k2);
    s.stage_state = x + half * s.k2;
    system.Dynamics(t + half, stage_view, u, k3);
    s.stage_state = x + h * s.k3;
    system.Dynamics(t + h, stage_view, u, k4);
    x += (h / 6.0) * (s.k1 + 2.0 * s.k2 + 2.0 * s.k3 + s.k4);
  }
}

template <class State, class StageVector, class JacobianX, class JacobianU,
          class SensitivityMatrix>
void Rk4SensitivitySteps(const OdeSystem& system, const FixedStepGrid& grid,
                         const VectorConstRef& u, State& x, StateStages<StageVector> s,
                         SensitivityStages<JacobianX, JacobianU, SensitivityMatrix> w) {
  constexpr int kInputs = JacobianU::ColsAtCompileTime;
  const Eigen::Index n = x.size();
  const Eigen::Index k = u.size();
  w.sensitivity.leftCols(n).setIdentity();
  w.sensitivity.rightCols(k).setZero();

  // Stage j of the variational equation: K_j = df/dx(X_j) W_j + [0 | df/du(X_j)], where X_j and
  // W_j are the stage state and stage sensitivity built with the same tableau as the state.
  // Views built once: converting fixed-size storage to the Ref parameters on every call would
  // construct (and destroy) a temporary per stage.
  const VectorConstRef x_view(x);
  const VectorConstRef stage_view(s.stage_state);
  VectorRef k1(s.k1), k2(s.k2), k3(s.k3), k4(s.k4);
  MatrixRef dfdx_view(w.dfdx);
  MatrixRef dfdu_view(w.dfdu);
  auto stage = [&](double t, const VectorConstRef& state, const SensitivityMatrix& sensitivity,
                   VectorRef& k_out, SensitivityMatrix& K_out) {
    system.DynamicsAndJacobians(t, state, u, k_out, dfdx_view, dfdu_view);
    K_out.noalias() = w.dfdx * sensitivity;
    K_out.template rightCols<kInputs>(k) += w.dfdu;
  };

  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    const double h = grid.time(i + 1) - t;
    const double half = 0.5 * h;
    stage(t, x_view, w.sensitivity, k1, w.K1);
    s.stage_state = x + half * s.k1;
    w.stage_sensitivity = w.sensitivity + half * w.K1;
    stage(t + half, stage_view, w.stage_sensitivity, k2, w.K2);
    s.stage_state = x + half * s.k2;
    w.stage_sensitivity = w.sensitivity + half * w.K2;
    stage(t + half, stage_view, w.stage_sensitivity, k3, w.K3);
    s.stage_state = x + h * s.k3;
    w.stage_sensitivity = w.sensitivity + h * w.K3;
    stage(t + h, stage_view, w.stage_sensitivity, k4, w.K4);
    x += (h / 6.0) * (s.k1 + 2.0 * s.k2 + 2.0 * s.k3 + s.k4);
    w.sensitivity += (h / 6.0) * (w.K1 + 2.0 * w.K2 + 2.0 * w.K3 + w.K4);
  }
}

}  // namespace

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
  const FixedStepGrid grid(t0, t1, settings_);
  const bool fixed_size = internal::DispatchStateSize(x.size(), [&](auto state_size) {
    constexpr int kN = decltype(state_size)::value;
    using StageVector = Eigen::Matrix<double, kN, 1>;
    StageVector state = x;
    StageVector stage_state, k1, k2, k3, k4;
    Rk4Steps(system, grid, u, state, StateStages<StageVector>{stage_state, k1, k2, k3, k4});
    x = state;
  });
  if (!fixed_size) {
    Resize(x.size(), u.size());
    Rk4Steps(system, grid, u, x, StateStages<Vector>{stage_state_, k1_, k2_, k3_, k4_});
  }
  const std::int64_t steps = grid.step_count();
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
  const FixedStepGrid grid(t0, t1, settings_);
  const bool fixed_size =
      internal::DispatchStateAndInputSize(n, k, [&](auto state_size, auto input_size) {
        constexpr int kN = decltype(state_size)::value;
        constexpr int kK = decltype(input_size)::value;
        using StageVector = Eigen::Matrix<double, kN, 1>;
        using JacobianX = Eigen::Matrix<double, kN, kN>;
        using JacobianU = Eigen::Matrix<double, kN, kK>;
        using SensitivityMatrix = Eigen::Matrix<double, kN, kN + kK>;
        StageVector state = x;
        StageVector stage_state, k1, k2, k3, k4;
        JacobianX dfdx;
        JacobianU dfdu;
        SensitivityMatrix sensitivity, stage_sensitivity, K1, K2, K3, K4;
        Rk4SensitivitySteps(
            system, grid, u, state, StateStages<StageVector>{stage_state, k1, k2, k3, k4},
            SensitivityStages<JacobianX, JacobianU, SensitivityMatrix>{
                dfdx, dfdu, sensitivity, stage_sensitivity, K1, K2, K3, K4});
        x = state;
        dx_dx0 = sensitivity.template leftCols<kN>();
        dx_du = sensitivity.template rightCols<kK>();
      });
  if (!fixed_size) {
    Resize(n, k);
    Rk4SensitivitySteps(system, grid, u, x,
                        StateStages<Vector>{stage_state_, k1_, k2_, k3_, k4_},
                        SensitivityStages<Matrix, Matrix, Matrix>{dfdx_, dfdu_, sensitivity_,
                                                                  stage_sensitivity_, K1_, K2_,
                                                                  K3_, K4_});
    dx_dx0 = sensitivity_.leftCols(n);
    dx_du = sensitivity_.rightCols(k);
  }
  const std::int64_t steps = grid.step_count();
  IntegratorStatistics& statistics = mutable_statistics();
  statistics.steps += steps;
  statistics.rhs_evaluations += 4 * steps;
  statistics.jacobian_evaluations += 4 * steps;
  statistics.sensitivity_rhs_evaluations += 4 * steps;
}

}  // namespace lookahead
