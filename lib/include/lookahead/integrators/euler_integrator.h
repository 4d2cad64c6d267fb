#pragma once
/// @file
/// Forward Euler, the paper's scheme: x_{i+1} = x_i + h f(t_i, x_i, u). Order 1, no error
/// estimate. Sensitivities are the exact derivative of this map:
/// W_{i+1} = W_i + h (df/dx W_i + [0 | df/du]), W = [dx/dx0 | dx/du], W_0 = [I | 0].

#include <memory>

#include "lookahead/integrators/fixed_step_integrator.h"

namespace lookahead {

/// Forward Euler (`euler`), the paper's scheme, with the exact sensitivities of its map.
class EulerIntegrator final : public FixedStepIntegrator {
 public:
  /// @throws std::invalid_argument as ValidateFixedStepSettings.
  explicit EulerIntegrator(const FixedStepSettings& settings = {})
      : FixedStepIntegrator("euler", FixedStepScheme::kEuler, settings) {}

  std::unique_ptr<Integrator> Clone() const override {
    return std::make_unique<EulerIntegrator>(settings());
  }
};

}  // namespace lookahead
