#pragma once
/// @file
/// SUNDIALS CVODES: variable-order, variable-step BDF (orders 1-5, Newton iteration with a
/// dense direct linear solver and the system's Jacobian) or Adams-Moulton (orders 1-12,
/// fixed-point iteration), with local error control on rtol, atol. Sensitivities by forward
/// sensitivity analysis (staggered corrector) with respect to the initial state and the held
/// input, with the sensitivity right-hand side df/dx s + df/du e_j built from the system's
/// Jacobians. No SUNDIALS header leaks from here: the solver lives in a private workspace that
/// is created once and re-initialised (CVodeReInit, CVodeSensReInit) on every call.

#include <memory>

#include "lookahead/integrators/integrator.h"

namespace lookahead {

/// SUNDIALS CVODES as an Integrator, `cvodes-bdf` or `cvodes-adams` (see the file's description);
/// move-only.
class CvodesIntegrator final : public Integrator {
 public:
  /// CVODES's linear multistep family: BDF (stiff, Newton iteration) or Adams-Moulton (non-stiff,
  /// fixed-point iteration).
  enum class Method { kBdf, kAdams };

  /// The settings of one CVODES solver; each is checked by the constructor.
  struct Options {
    /// The multistep family (BDF by default).
    Method method = Method::kBdf;
    double rtol = 1e-8;   ///< > 0
    double atol = 1e-10;  ///< > 0
    long max_steps = 100000;  ///< CVodeSetMaxNumSteps, >= 1
    int max_error_test_failures = 7;  ///< per step, CVodeSetMaxErrTestFails (CVODES default), >= 1
    int max_convergence_failures = 10;  ///< per step, CVodeSetMaxConvFails (CVODES default), >= 1
    double initial_step = 0.0;  ///< CVodeSetInitStep; 0: CVODES estimates it; >= 0
    bool sensitivity_error_control = true;  ///< CVodeSetSensErrCon
  };

  /// @throws std::invalid_argument on rtol, atol <= 0, max_steps, max_error_test_failures or
  ///   max_convergence_failures < 1, or initial_step < 0.
  explicit CvodesIntegrator(const Options& options);
  ~CvodesIntegrator() override;
  /// Takes over the solver workspaces of another integrator.
  CvodesIntegrator(CvodesIntegrator&&) noexcept;
  /// Takes over the solver workspaces of another integrator, freeing its own.
  CvodesIntegrator& operator=(CvodesIntegrator&&) noexcept;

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
  /// Integrates the k sensitivities dx/du alone (a solver of its own, created on first use).
  void DoAdvanceWithInputSensitivity(const OdeSystem& system, double t0, double t1,
                                     const VectorConstRef& u, VectorRef x,
                                     MatrixRef dx_du) override;

 private:
  struct Workspace;  // SUNContext, N_Vectors, CVODES memory, linear solver; defined in the .cc
  Options options_;
  std::unique_ptr<Workspace> workspace_;        // n + k sensitivities (and Advance)
  std::unique_ptr<Workspace> input_workspace_;  // k sensitivities: dx/du alone
};

}  // namespace lookahead
