#pragma once
/// @file
/// Boost.Odeint's bulirsch_stoer (Gragg-Bulirsch-Stoer extrapolation of the modified midpoint
/// rule, order and step adapted together, error control on rtol, atol) on an Eigen state.
/// Sensitivities by integrating the augmented system (x, vec(dx/dx0), vec(dx/du)), all of it
/// under odeint's own error checker: sensitivity_error_control = false is refused.

#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/odeint_adaptive_options.h"

namespace lookahead {

/// Boost.Odeint's Bulirsch-Stoer extrapolation as an Integrator, `odeint-bulirsch-stoer` (see the
/// file's description).
class OdeintBulirschStoerIntegrator final : public Integrator {
 public:
  /// Its settings: tolerances and step limit.
  using Options = OdeintAdaptiveOptions;

  /// @throws std::invalid_argument on rtol, atol <= 0 or max_steps < 1, or
  ///   sensitivity_error_control = false.
  explicit OdeintBulirschStoerIntegrator(const Options& options);
  ~OdeintBulirschStoerIntegrator() override;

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
