#pragma once
/// @file
/// The classical Runge-Kutta method of order 4 (Butcher tableau c = (0, 1/2, 1/2, 1),
/// a21 = a32 = 1/2, a43 = 1, b = (1, 2, 2, 1)/6). No error estimate. Sensitivities are the exact
/// derivative of the discrete map: the same tableau applied to the variational equation with
/// each stage's Jacobian evaluated at that stage's state.

#include <memory>

#include "lookahead/integrators/fixed_step_integrator.h"

namespace lookahead {

/// Classical Runge-Kutta of order 4 (`rk4`) with the exact sensitivities of its map.
class RungeKutta4Integrator final : public FixedStepIntegrator {
 public:
  /// @throws std::invalid_argument as ValidateFixedStepSettings.
  explicit RungeKutta4Integrator(const FixedStepSettings& settings = {})
      : FixedStepIntegrator("rk4", FixedStepScheme::kRungeKutta4, settings) {}

  std::unique_ptr<Integrator> Clone() const override {
    return std::make_unique<RungeKutta4Integrator>(settings());
  }
};

}  // namespace lookahead
