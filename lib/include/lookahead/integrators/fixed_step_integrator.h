#pragma once
/// @file
/// The shared body of the fixed-step schemes (EulerIntegrator, RungeKutta4Integrator): builds
/// the grid, runs the scheme's loop from fixed_step_kernels.h (in the system's compiled fast
/// path when it has one, else through its virtual functions, with compile-time sizes for
/// n <= 4, k <= 2) and counts. Dynamic-size storage is kept between calls: no allocation per
/// call once sized.

#include <string>

#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/kernels/fixed_step_kernels.h"
#include "lookahead/kernels/fixed_step_run.h"
#include "lookahead/integrators/integrator.h"

namespace lookahead {

/// Base of EulerIntegrator and RungeKutta4Integrator: the grid, the kernels of fixed_step_kernels.h
/// and the counters (see the file's description).
class FixedStepIntegrator : public Integrator {
 public:
  bool is_fixed_step() const final { return true; }
  /// The step size or step count it was created with.
  const FixedStepSettings& settings() const { return settings_; }
  /// Which loop it runs: forward Euler or classical RK4.
  FixedStepScheme scheme() const { return scheme_; }

 protected:
  /// @throws std::invalid_argument as ValidateFixedStepSettings.
  FixedStepIntegrator(std::string name, FixedStepScheme scheme,
                      const FixedStepSettings& settings);

  void DoAdvance(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                 VectorRef x) final;
  void DoAdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                  const VectorConstRef& u, VectorRef x, MatrixRef dx_dx0,
                                  MatrixRef dx_du) final;
  void DoAdvanceWithInputSensitivity(const OdeSystem& system, double t0, double t1,
                                     const VectorConstRef& u, VectorRef x,
                                     MatrixRef dx_du) final;

 private:
  void Run(const OdeSystem& system, const FixedStepRun& run);

  FixedStepScheme scheme_;
  FixedStepSettings settings_;
  // Storage for systems beyond the compile-time sizes, sized on first use.
  fixed_step::StateStages<Eigen::Dynamic> state_storage_;
  fixed_step::SensitivityStages<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>
      sensitivity_storage_;
};

}  // namespace lookahead
