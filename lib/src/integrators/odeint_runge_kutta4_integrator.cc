#include "lookahead/integrators/odeint_runge_kutta4_integrator.h"

#include <cstdint>
#include <string>

#include "fixed_size_dispatch.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "odeint_augmented_system.h"

namespace lookahead {
namespace {

namespace odeint = boost::numeric::odeint;

constexpr const char* kName = "odeint-rk4";

using Stepper = odeint::runge_kutta4<Vector, double, Vector, double, odeint_detail::OdeintAlgebra,
                                     odeint_detail::OdeintOperations, odeint_detail::OdeintResizer>;

[[noreturn]] void ThrowNonFinite(double t0, double t1, double time, double step) {
  throw SolverError(kName, "NON_FINITE_STATE", 0, time, step,
                    "Advance from t0 = " + FormatNumber(t0) + " to t1 = " + FormatNumber(t1) +
                        ": the state is not finite after a step");
}

// Steps system over the grid of [t0, t1]: do_step from t_i to t_{i+1}, both computed as
// t0 + i h by the grid (never accumulated), the last one ending on t1 exactly.
template <class AnyStepper, class System, class State>
void StepOverGrid(AnyStepper& stepper, System system, double t0, double t1,
                  const FixedStepSettings& settings, State& state,
                  IntegratorStatistics& statistics) {
  const FixedStepGrid grid(t0, t1, settings);
  const std::int64_t count = grid.step_count();
  for (std::int64_t i = 0; i < count; ++i) {
    const double t_begin = grid.time(i);
    const double t_end = grid.time(i + 1);
    stepper.do_step(system, state, t_begin, t_end - t_begin);
    ++statistics.steps;
    if (!state.allFinite()) ThrowNonFinite(t0, t1, t_end, t_end - t_begin);
  }
}

// The augmented right-hand side with compile-time sizes: n states, k inputs, W with kM columns
// ([dx/dx0 | dx/du], kM = n + k, or dx/du alone, kM = k). Its state is a fixed-size Eigen
// vector on the stack, so odeint's stage arithmetic (vector_space_algebra) is unrolled and
// nothing is resized; f and the Jacobians still come from one virtual DynamicsAndJacobians
// call per stage. The same arithmetic as AugmentedRightHandSide, entry for entry.
template <int kN, int kK, int kM>
class FixedSizeAugmentedRhs {
 public:
  using State = Eigen::Matrix<double, kN + kN * kM, 1>;

  FixedSizeAugmentedRhs(const OdeSystem& system, const VectorConstRef& u,
                        IntegratorStatistics& statistics)
      : system_(&system), u_(&u), statistics_(&statistics) {}

  void operator()(const State& z, State& zdot, double t) const {
    Eigen::Matrix<double, kN, kN> dfdx;
    Eigen::Matrix<double, kN, kK> dfdu;
    system_->DynamicsAndJacobians(t, z.template head<kN>(), *u_, zdot.template head<kN>(), dfdx,
                                  dfdu);
    const Eigen::Map<const Eigen::Matrix<double, kN, kM>> sensitivities(z.data() + kN);
    Eigen::Map<Eigen::Matrix<double, kN, kM>> sensitivities_dot(zdot.data() + kN);
    sensitivities_dot.noalias() = dfdx * sensitivities;
    sensitivities_dot.template rightCols<kK>() += dfdu;
    ++statistics_->rhs_evaluations;
    ++statistics_->jacobian_evaluations;
    ++statistics_->sensitivity_rhs_evaluations;
  }

 private:
  const OdeSystem* system_;
  const VectorConstRef* u_;
  IntegratorStatistics* statistics_;
};

// The fixed-size route of dx/du alone (the lookahead's case) for n <= 4, k <= 2 (false
// otherwise): the augmented state (x, vec(dx/du)) on the stack, odeint's runge_kutta4 on it,
// dx/du(t0) = 0. Only this path is compiled for fixed sizes: each size pair is an instantiation
// of the stepper (about 3 s of compile time apiece), and dg/dx requests take the dynamic path.
bool AdvanceInputSensitivityFixedSize(const OdeSystem& system, double t0, double t1,
                                      const VectorConstRef& u, VectorRef x, MatrixRef dx_du,
                                      const FixedStepSettings& settings,
                                      IntegratorStatistics& statistics) {
  return internal::DispatchStateAndInputSize(x.size(), u.size(), [&](auto n_size, auto k_size) {
    constexpr int kN = decltype(n_size)::value;
    constexpr int kK = decltype(k_size)::value;
    using Rhs = FixedSizeAugmentedRhs<kN, kK, kK>;
    using State = typename Rhs::State;
    using FixedStepper =
        odeint::runge_kutta4<State, double, State, double, odeint::vector_space_algebra,
                             odeint::default_operations, odeint::never_resizer>;
    State z = State::Zero();
    z.template head<kN>() = x;
    FixedStepper stepper;
    StepOverGrid(stepper, Rhs(system, u, statistics), t0, t1, settings, z, statistics);
    x = z.template head<kN>();
    dx_du = Eigen::Map<const Eigen::Matrix<double, kN, kK>>(z.data() + kN);
  });
}

}  // namespace

struct OdeintRungeKutta4Integrator::Workspace {
  // One stepper per path, so alternating the calls does not resize odeint's stage buffers
  // back and forth (the dynamic-size routes).
  Stepper state_stepper;
  Stepper augmented_stepper;
  Stepper input_augmented_stepper;
  Vector state;      // x alone (DoAdvance)
  Vector augmented;  // (x, vec(dx/dx0), vec(dx/du)) (DoAdvanceWithSensitivities)
  Vector input_augmented;  // (x, vec(dx/du)) (DoAdvanceWithInputSensitivity)
  odeint_detail::JacobianScratch jacobians;
};

OdeintRungeKutta4Integrator::OdeintRungeKutta4Integrator(const FixedStepSettings& settings)
    : Integrator(kName), settings_(settings), workspace_(std::make_unique<Workspace>()) {
  ValidateFixedStepSettings(settings_);
}

OdeintRungeKutta4Integrator::~OdeintRungeKutta4Integrator() = default;

std::unique_ptr<Integrator> OdeintRungeKutta4Integrator::Clone() const {
  return std::make_unique<OdeintRungeKutta4Integrator>(settings_);
}

void OdeintRungeKutta4Integrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                            const VectorConstRef& u, VectorRef x) {
  Workspace& workspace = *workspace_;
  workspace.state = x;  // reallocates only when the dimension changes
  StepOverGrid(workspace.state_stepper,
               odeint_detail::StateRightHandSide(system, u, mutable_statistics()), t0, t1,
               settings_, workspace.state, mutable_statistics());
  x = workspace.state;
}

// RK4 applied to the augmented system is the exact derivative of the RK4 map of x (explicit
// Runge-Kutta methods commute with linearisation), so dx_dx0 and dx_du are discrete-exact.
void OdeintRungeKutta4Integrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                             double t1, const VectorConstRef& u,
                                                             VectorRef x, MatrixRef dx_dx0,
                                                             MatrixRef dx_du) {
  Workspace& workspace = *workspace_;
  const Eigen::Index k = u.size();
  workspace.jacobians.Resize(x.size(), k);
  odeint_detail::InitializeAugmentedState(x, k, workspace.augmented);
  StepOverGrid(
      workspace.augmented_stepper,
      odeint_detail::AugmentedRightHandSide(system, u, workspace.jacobians, mutable_statistics()),
      t0, t1, settings_, workspace.augmented, mutable_statistics());
  odeint_detail::ExtractAugmentedState(workspace.augmented, x, dx_dx0, dx_du);
}

// dx/du alone: each column of W follows its own recursion, so this gives the dx/du of
// DoAdvanceWithSensitivities with k columns of work instead of n + k.
void OdeintRungeKutta4Integrator::DoAdvanceWithInputSensitivity(const OdeSystem& system,
                                                                double t0, double t1,
                                                                const VectorConstRef& u,
                                                                VectorRef x, MatrixRef dx_du) {
  if (AdvanceInputSensitivityFixedSize(system, t0, t1, u, x, dx_du, settings_,
                                       mutable_statistics())) {
    return;
  }
  Workspace& workspace = *workspace_;
  const Eigen::Index k = u.size();
  workspace.jacobians.Resize(x.size(), k);
  odeint_detail::InitializeInputAugmentedState(x, k, workspace.input_augmented);
  StepOverGrid(workspace.input_augmented_stepper,
               odeint_detail::AugmentedRightHandSide(system, u, workspace.jacobians,
                                                     mutable_statistics(), true),
               t0, t1, settings_, workspace.input_augmented, mutable_statistics());
  odeint_detail::ExtractInputAugmentedState(workspace.input_augmented, x, dx_du);
}

}  // namespace lookahead
