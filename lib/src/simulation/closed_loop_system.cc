#include "lookahead/simulation/closed_loop_system.h"

#include <limits>

#include "lookahead/core/validation.h"

namespace lookahead {

ClosedLoopSystem::ClosedLoopSystem(NewtonFlowController& controller)
    : controller_(controller),
      plant_(controller.predictor().plant()),
      n_(plant_.state_dimension()),
      k_(plant_.input_dimension()) {}

ClosedLoopSystem::ClosedLoopSystem(NewtonFlowController& controller, const Plant& plant)
    : controller_(controller),
      plant_(plant),
      n_(plant.state_dimension()),
      k_(plant.input_dimension()) {
  const Plant& model = controller.predictor().plant();
  RequireDimension("ClosedLoopSystem", "plant state dimension", n_, model.state_dimension());
  RequireDimension("ClosedLoopSystem", "plant input dimension", k_, model.input_dimension());
}

void ClosedLoopSystem::Dynamics(double t, const VectorConstRef& z,
                                const VectorConstRef& /*input*/, VectorRef zdot) const {
  if (!z.allFinite()) {
    zdot.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const auto x = z.head(n_);
  const auto u = z.tail(k_);
  plant_.Dynamics(t, x, u, zdot.head(n_));
  controller_.InputRate(t, x, u, zdot.tail(k_));
}

}  // namespace lookahead
