#pragma once
/// @file
/// Boost.Odeint's runge_kutta4 stepper (classical RK4, order 4, fixed step) on an Eigen state.
/// Sensitivities by integrating the augmented system (x, vec(dx/dx0), vec(dx/du)) with the same
/// stepper, which is the exact derivative of the discrete map; dx/du alone (the lookahead's
/// case) integrates (x, vec(dx/du)) only, and for n <= 4 states and k <= 2 inputs on a
/// fixed-size Eigen state (odeint's vector_space_algebra on it: unrolled stage arithmetic, no
/// resizing); everything else on dynamic-size Eigen vectors.

#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/integrators/integrator.h"

namespace lookahead {

/// Boost.Odeint's classical RK4 as an Integrator, `odeint-rk4` (see the file's description).
class OdeintRungeKutta4Integrator final : public Integrator {
 public:
  /// @throws std::invalid_argument as ValidateFixedStepSettings.
  explicit OdeintRungeKutta4Integrator(const FixedStepSettings& settings = {});
  ~OdeintRungeKutta4Integrator() override;

  std::unique_ptr<Integrator> Clone() const override;
  bool is_fixed_step() const override { return true; }
  /// The step size or step count it was created with.
  const FixedStepSettings& settings() const { return settings_; }

 protected:
  void DoAdvance(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                 VectorRef x) override;
  void DoAdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                  const VectorConstRef& u, VectorRef x, MatrixRef dx_dx0,
                                  MatrixRef dx_du) override;
  void DoAdvanceWithInputSensitivity(const OdeSystem& system, double t0, double t1,
                                     const VectorConstRef& u, VectorRef x,
                                     MatrixRef dx_du) override;

 private:
  struct Workspace;  // the odeint stepper and its Eigen buffers; defined in the .cc
  FixedStepSettings settings_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace lookahead
