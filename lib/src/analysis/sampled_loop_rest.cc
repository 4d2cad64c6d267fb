#include "lookahead/analysis/sampled_loop_rest.h"

#include <cmath>
#include <memory>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/simulation/interval_integrators.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {

SampleFlow PlantSampleFlow(const Plant& plant, const Equilibrium& equilibrium,
                           const std::string& integrator, double dt, double h) {
  constexpr const char* kContext = "PlantSampleFlow";
  RequirePositive(kContext, "h", h);
  const int n = plant.state_dimension();
  const int k = plant.input_dimension();
  RequireDimension(kContext, "equilibrium.x", equilibrium.x.size(), n);
  RequireDimension(kContext, "equilibrium.u", equilibrium.u.size(), k);
  SampleFlow flow{Matrix(n, n), Matrix(n, k)};
  if (integrator == "continuous") {
    Matrix A(n, n);
    Matrix B(n, k);
    plant.DynamicsJacobians(0.0, equilibrium.x, equilibrium.u, A, B);
    const LtiFlow exact = ComputeLtiFlow(LtiPlant(A, B, Matrix::Identity(n, n)), h);
    flow.transition = exact.transition;
    flow.input_gain = exact.input_gain;
    return flow;
  }
  IntegratorConfig config;
  config.name = integrator;
  if (IsFixedStepIntegratorName(integrator)) {
    RequirePositive(kContext, "dt", dt);
    config.step_size = dt;
  }
  Vector x = equilibrium.x;
  MakeIntervalIntegrator(config, h)
      ->AdvanceWithSensitivities(plant, 0.0, h, equilibrium.u, x, flow.transition,
                                 flow.input_gain);
  return flow;
}

void AssembleSampledLoopJacobian(const SampleFlow& flow, const MatrixConstRef& jacobian,
                                 double h, MatrixRef map) {
  constexpr const char* kContext = "AssembleSampledLoopJacobian";
  RequirePositive(kContext, "h", h);
  const Eigen::Index n = flow.transition.rows();
  const Eigen::Index k = flow.input_gain.cols();
  RequireShape(kContext, "flow.input_gain", flow.input_gain, n, k);
  RequireShape(kContext, "jacobian", jacobian, n + k, n + k);
  RequireShape(kContext, "map", map, n + k, n + k);
  map.topLeftCorner(n, n) = flow.transition;
  map.topRightCorner(n, k) = flow.input_gain;
  map.bottomRows(k) = h * jacobian.bottomRows(k);
  map.bottomRightCorner(k, k).diagonal().array() += 1.0;
}

SampledLoopIndicator::SampledLoopIndicator(const Plant& plant, const Equilibrium& equilibrium,
                                           const std::string& integrator, double dt, double h)
    : h_(h),
      flow_(PlantSampleFlow(plant, equilibrium, integrator, dt, h)),
      map_(equilibrium.x.size() + equilibrium.u.size(),
           equilibrium.x.size() + equilibrium.u.size()) {}

double SampledLoopIndicator::SpectralRadius(ClosedLoopStabilityAnalyzer& analyzer, double T,
                                            double alpha) {
  AssembleSampledLoopJacobian(flow_, analyzer.Jacobian(T, alpha), h_, map_);
  return lookahead::SpectralRadius(map_);
}

double SampledLoopIndicator::GrowthRate(ClosedLoopStabilityAnalyzer& analyzer, double T,
                                        double alpha) {
  return std::log(SpectralRadius(analyzer, T, alpha)) / h_;
}

}  // namespace lookahead
