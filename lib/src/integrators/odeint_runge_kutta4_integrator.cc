#include "lookahead/integrators/odeint_runge_kutta4_integrator.h"

#include <cstdint>
#include <string>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "odeint_augmented_system.h"

namespace lookahead {
namespace {

constexpr const char* kName = "odeint-rk4";

using Stepper = boost::numeric::odeint::runge_kutta4<
    Vector, double, Vector, double, odeint_detail::OdeintAlgebra, odeint_detail::OdeintOperations,
    odeint_detail::OdeintResizer>;

[[noreturn]] void ThrowNonFinite(double t0, double t1, double time, double step) {
  throw SolverError(kName, "NON_FINITE_STATE", 0, time, step,
                    "Advance from t0 = " + FormatNumber(t0) + " to t1 = " + FormatNumber(t1) +
                        ": the state is not finite after a step");
}

// Steps system over the grid of [t0, t1]: do_step from t_i to t_{i+1}, both computed as
// t0 + i h by the grid (never accumulated), the last one ending on t1 exactly.
template <class System>
void StepOverGrid(Stepper& stepper, System system, double t0, double t1,
                  const FixedStepSettings& settings, Vector& state,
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

}  // namespace

struct OdeintRungeKutta4Integrator::Workspace {
  // One stepper per path, so alternating Advance and AdvanceWithSensitivities does not resize
  // odeint's stage buffers back and forth.
  Stepper state_stepper;
  Stepper augmented_stepper;
  Vector state;      // x alone (DoAdvance)
  Vector augmented;  // (x, vec(dx/dx0), vec(dx/du)) (DoAdvanceWithSensitivities)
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

void OdeintRungeKutta4Integrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                             double t1, const VectorConstRef& u,
                                                             VectorRef x, MatrixRef dx_dx0,
                                                             MatrixRef dx_du) {
  Workspace& workspace = *workspace_;
  const Eigen::Index k = u.size();
  workspace.jacobians.Resize(x.size(), k);
  odeint_detail::InitializeAugmentedState(x, k, workspace.augmented);
  // RK4 applied to the augmented system is the exact derivative of the RK4 map of x (explicit
  // Runge-Kutta methods commute with linearisation), so dx_dx0 and dx_du are discrete-exact.
  StepOverGrid(
      workspace.augmented_stepper,
      odeint_detail::AugmentedRightHandSide(system, u, workspace.jacobians, mutable_statistics()),
      t0, t1, settings_, workspace.augmented, mutable_statistics());
  odeint_detail::ExtractAugmentedState(workspace.augmented, x, dx_dx0, dx_du);
}

}  // namespace lookahead
