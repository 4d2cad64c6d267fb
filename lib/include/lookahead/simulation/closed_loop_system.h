#pragma once
/// @file
/// The closed loop as one ODE: z = (x, u),
/// z' = F(t, z) = (f(x, u), alpha (dg/du)^{-1} (r(t + T) - g(u))), every evaluation of F
/// running one lookahead.

#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/systems/ode_system.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// F(t, z) for z = (x, u) in R^{n + k}, input dimension 0. Forward Euler on this system is the
/// paper's loop: the update at step n uses x_n and u_n for both the plant and the controller.
///
/// Not thread-safe, unlike the OdeSystem default: Dynamics drives the controller's predictor,
/// which holds scratch. A z with a non-finite entry yields an all-NaN z' without running the
/// lookahead (so a divergence propagates to the end of the interval instead of throwing inside
/// the loop integrator).
class ClosedLoopSystem final : public OdeSystem {
 public:
  /// @param controller referenced (with its predictor's plant): must outlive the system.
  explicit ClosedLoopSystem(NewtonFlowController& controller);
  /// Model mismatch: x' = f(x, u) of `plant` while the controller predicts with its own model.
  /// @param plant referenced: must outlive the system.
  /// @throws std::invalid_argument when plant's state or input dimension differs from the
  ///   model's.
  /// @param controller referenced (with its predictor's model): must outlive the system.
  ClosedLoopSystem(NewtonFlowController& controller, const Plant& plant);

  int state_dimension() const override { return n_ + k_; }
  int input_dimension() const override { return 0; }
  /// zdot = (f(t, x, u), InputRate(t, x, u)) written through segments (no allocation).
  /// @throws what NewtonFlowController::InputRate throws (SingularJacobianError, SolverError).
  void Dynamics(double t, const VectorConstRef& z, const VectorConstRef& input,
                VectorRef zdot) const override;

  /// The plant simulated (the controller's model unless one was given).
  const Plant& plant() const { return plant_; }
  /// The controller whose InputRate is u'.
  NewtonFlowController& controller() const { return controller_; }
  /// n, the plant's state dimension (z has n + k entries).
  int plant_state_dimension() const { return n_; }
  /// k, the plant's input dimension.
  int plant_input_dimension() const { return k_; }

 private:
  NewtonFlowController& controller_;
  const Plant& plant_;
  int n_;
  int k_;
};

}  // namespace lookahead
