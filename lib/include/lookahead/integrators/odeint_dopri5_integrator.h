#pragma once
/// @file
/// Boost.Odeint's controlled runge_kutta_dopri5 (Dormand-Prince 5(4), FSAL, adaptive step with
/// error control on rtol, atol) on an Eigen state. Sensitivities by integrating the augmented
/// system (x, vec(dx/dx0), vec(dx/du)); with sensitivity_error_control = false only the state
/// components enter the error norm.

#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/odeint_adaptive_options.h"

namespace lookahead {

/// Boost.Odeint's Dormand-Prince 5(4) as an Integrator, `odeint-dopri5` (see the file's
/// description).
class OdeintDopri5Integrator final : public Integrator {
 public:
  /// Its settings: tolerances, step limit, sensitivities in the error norm.
  using Options = OdeintAdaptiveOptions;

  /// @throws std::invalid_argument on rtol, atol <= 0 or max_steps < 1.
  explicit OdeintDopri5Integrator(const Options& options);
  ~OdeintDopri5Integrator() override;

  std::unique_ptr<Integrator> Clone() const override;
  bool is_fixed_step() const override { return false; }
  /// The settings it was created with.
  const Options& options() const { return options_; }

 protected:
  void DoAdvance(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                 VectorRef x) override;
  void DoAdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                  const VectorConstRef& u, VectorRef x, MatrixRef dx_dx0,
                                  MatrixRef dx_du) override;

 private:
  struct Workspace;  // the odeint stepper and its Eigen buffers; defined in the .cc
  Options options_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace lookahead
