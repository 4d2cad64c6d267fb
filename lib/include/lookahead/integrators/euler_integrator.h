#pragma once
/// @file
/// Forward Euler, the paper's scheme: x_{i+1} = x_i + h f(t_i, x_i, u). Order 1, no error
/// estimate. Sensitivities are the exact derivative of this map:
/// W_{i+1} = W_i + h (df/dx W_i + [0 | df/du]), W = [dx/dx0 | dx/du], W_0 = [I | 0].

#include "lookahead/integrators/fixed_step_grid.h"
#include "lookahead/integrators/integrator.h"

namespace lookahead {

class EulerIntegrator final : public Integrator {
 public:
  /// @throws std::invalid_argument as ValidateFixedStepSettings.
  explicit EulerIntegrator(const FixedStepSettings& settings = {});

  std::unique_ptr<Integrator> Clone() const override;
  bool is_fixed_step() const override { return true; }
  const FixedStepSettings& settings() const { return settings_; }

 protected:
  void DoAdvance(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                 VectorRef x) override;
  void DoAdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                  const VectorConstRef& u, VectorRef x, MatrixRef dx_dx0,
                                  MatrixRef dx_du) override;

 private:
  void Resize(Eigen::Index n, Eigen::Index k);

  FixedStepSettings settings_;
  // Scratch, sized once per system dimension.
  Vector xdot_;
  Matrix dfdx_;
  Matrix dfdu_;
  Matrix sensitivity_rate_;  // n x (n + k)
  Matrix sensitivity_;       // n x (n + k): [dx/dx0 | dx/du]
};

}  // namespace lookahead
