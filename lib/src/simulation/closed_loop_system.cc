#include "lookahead/simulation/closed_loop_system.h"

#include <limits>

namespace lookahead {

ClosedLoopSystem::ClosedLoopSystem(NewtonFlowController& controller)
    : controller_(controller),
      plant_(controller.predictor().plant()),
      n_(plant_.state_dimension()),
      k_(plant_.input_dimension()) {}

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
