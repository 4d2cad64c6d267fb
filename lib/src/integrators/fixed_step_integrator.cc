#include "lookahead/integrators/fixed_step_integrator.h"

#include <utility>

#include "fixed_size_dispatch.h"

namespace lookahead {
namespace {

// Calls the system's virtual functions on Ref views of the kernel's storage (built once per
// run: converting storage to a Ref parameter at every call would build a temporary per stage).
class VirtualEvaluator {
 public:
  explicit VirtualEvaluator(const OdeSystem& system) : system_(system) {}

  template <class V>
  VectorConstRef ReadView(const V& v) const { return VectorConstRef(v); }
  template <class V>
  VectorRef WriteView(V& v) const { return VectorRef(v); }
  template <class M>
  MatrixRef WriteMatrixView(M& m) const { return MatrixRef(m); }

  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                const VectorRef& xdot) const {
    system_.Dynamics(t, x, u, xdot);
  }
  void DynamicsAndJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                            const VectorRef& xdot, const MatrixRef& dfdx,
                            const MatrixRef& dfdu) const {
    system_.DynamicsAndJacobians(t, x, u, xdot, dfdx, dfdu);
  }

 private:
  const OdeSystem& system_;
};

int StagesPerStep(FixedStepScheme scheme) { return scheme == FixedStepScheme::kEuler ? 1 : 4; }

}  // namespace

FixedStepIntegrator::FixedStepIntegrator(std::string name, FixedStepScheme scheme,
                                         const FixedStepSettings& settings)
    : Integrator(std::move(name)), scheme_(scheme), settings_(settings) {
  ValidateFixedStepSettings(settings_);
}

void FixedStepIntegrator::Run(const OdeSystem& system, const FixedStepRun& run) {
  const bool with_sensitivities = run.dx_du != nullptr;
  if (!system.RunFixedStepKernel(run)) {
    const VirtualEvaluator f(system);
    const VectorConstRef& u = *run.u;
    const Eigen::Index n = run.x->size();
    const Eigen::Index k = u.size();
    bool fixed_size = false;
    if (!with_sensitivities) {
      fixed_size = internal::DispatchStateSize(n, [&](auto state_size) {
        fixed_step::RunStateFixedSize<decltype(state_size)::value>(f, run, u);
      });
      if (!fixed_size) {
        state_storage_.Resize(n);
        fixed_step::RunState(f, run, u, state_storage_);
      }
    } else {
      fixed_size =
          internal::DispatchStateAndInputSize(n, k, [&](auto state_size, auto input_size) {
            fixed_step::RunFixedSize<decltype(state_size)::value, decltype(input_size)::value>(
                f, run, u);
          });
      if (!fixed_size) {
        state_storage_.Resize(n);
        sensitivity_storage_.Resize(n, k, run.dx_dx0 != nullptr ? n + k : k);
        fixed_step::RunWithSensitivities(f, run, u, state_storage_, sensitivity_storage_);
      }
    }
  }
  const std::int64_t steps = run.grid->step_count();
  const std::int64_t stage_evaluations = StagesPerStep(scheme_) * steps;
  IntegratorStatistics& statistics = mutable_statistics();
  statistics.steps += steps;
  statistics.rhs_evaluations += stage_evaluations;
  if (with_sensitivities) {
    statistics.jacobian_evaluations += stage_evaluations;
    statistics.sensitivity_rhs_evaluations += stage_evaluations;
  }
}

void FixedStepIntegrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                    const VectorConstRef& u, VectorRef x) {
  const FixedStepGrid grid(t0, t1, settings_);
  Run(system, FixedStepRun{scheme_, &grid, &u, &x, nullptr, nullptr});
}

void FixedStepIntegrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                     double t1, const VectorConstRef& u,
                                                     VectorRef x, MatrixRef dx_dx0,
                                                     MatrixRef dx_du) {
  const FixedStepGrid grid(t0, t1, settings_);
  Run(system, FixedStepRun{scheme_, &grid, &u, &x, &dx_dx0, &dx_du});
}

void FixedStepIntegrator::DoAdvanceWithInputSensitivity(const OdeSystem& system, double t0,
                                                        double t1, const VectorConstRef& u,
                                                        VectorRef x, MatrixRef dx_du) {
  const FixedStepGrid grid(t0, t1, settings_);
  Run(system, FixedStepRun{scheme_, &grid, &u, &x, nullptr, &dx_du});
}

}  // namespace lookahead
