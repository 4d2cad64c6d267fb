#pragma once
/// @file
/// The classical Runge-Kutta method of order 4 (Butcher tableau c = (0, 1/2, 1/2, 1),
/// a21 = a32 = 1/2, a43 = 1, b = (1, 2, 2, 1)/6). No error estimate. Sensitivities are the exact
/// derivative of the discrete map: the same tableau applied to the variational equation with
/// each stage's Jacobian evaluated at that stage's state.

#include "lookahead/integrators/fixed_step_grid.h"
#include "lookahead/integrators/integrator.h"

namespace lookahead {

class RungeKutta4Integrator final : public Integrator {
 public:
  /// @throws std::invalid_argument as ValidateFixedStepSettings.
  explicit RungeKutta4Integrator(const FixedStepSettings& settings = {});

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
  Vector stage_state_;
  Vector k1_, k2_, k3_, k4_;
  Matrix dfdx_;
  Matrix dfdu_;
  Matrix sensitivity_;        // n x (n + k): [dx/dx0 | dx/du]
  Matrix stage_sensitivity_;  // n x (n + k)
  Matrix K1_, K2_, K3_, K4_;  // n x (n + k)
};

}  // namespace lookahead
