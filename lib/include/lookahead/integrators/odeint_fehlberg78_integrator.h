#pragma once
/// @file
/// Boost.Odeint's controlled runge_kutta_fehlberg78 (Fehlberg 7(8): 13 stages, order 8
/// propagated, error estimate of order 7; adaptive step with error control on rtol, atol) on an
/// Eigen state. Sensitivities by integrating the augmented system (x, vec(dx/dx0), vec(dx/du));
/// with sensitivity_error_control = false only the state components enter the error norm.

#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/odeint_adaptive_options.h"

namespace lookahead {

/// Boost.Odeint's Fehlberg 7(8) as an Integrator, `odeint-rk78` (see the file's description).
class OdeintFehlberg78Integrator final : public Integrator {
 public:
  /// Its settings: tolerances, step limit, sensitivities in the error norm.
  using Options = OdeintAdaptiveOptions;

  /// @throws std::invalid_argument on rtol, atol <= 0 or max_steps < 1.
  explicit OdeintFehlberg78Integrator(const Options& options);
  ~OdeintFehlberg78Integrator() override;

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
