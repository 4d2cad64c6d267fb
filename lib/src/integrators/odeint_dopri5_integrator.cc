#include "lookahead/integrators/odeint_dopri5_integrator.h"

#include "odeint_adaptive_path.h"

namespace lookahead {
namespace {

constexpr const char* kName = "odeint-dopri5";

using Scheme = odeint_detail::ControlledRungeKuttaScheme<
    boost::numeric::odeint::runge_kutta_dopri5<Vector, double, Vector, double,
                                               odeint_detail::OdeintAlgebra,
                                               odeint_detail::OdeintOperations,
                                               odeint_detail::OdeintResizer>,
    5>;

}  // namespace

struct OdeintDopri5Integrator::Workspace : odeint_detail::AdaptiveWorkspace<Scheme> {
  using AdaptiveWorkspace::AdaptiveWorkspace;
};

OdeintDopri5Integrator::OdeintDopri5Integrator(const Options& options)
    : Integrator(kName), options_(options) {
  ValidateOdeintAdaptiveOptions("OdeintDopri5Integrator::Options", options_);
  workspace_ = std::make_unique<Workspace>(options_.atol, options_.rtol);
}

OdeintDopri5Integrator::~OdeintDopri5Integrator() = default;

std::unique_ptr<Integrator> OdeintDopri5Integrator::Clone() const {
  return std::make_unique<OdeintDopri5Integrator>(options_);
}

void OdeintDopri5Integrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                       const VectorConstRef& u, VectorRef x) {
  odeint_detail::AdvanceState(*workspace_, system, t0, t1, u, x, options_, kName,
                              mutable_statistics());
}

void OdeintDopri5Integrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                        double t1, const VectorConstRef& u,
                                                        VectorRef x, MatrixRef dx_dx0,
                                                        MatrixRef dx_du) {
  odeint_detail::AdvanceAugmented(*workspace_, system, t0, t1, u, x, dx_dx0, dx_du, options_,
                                  kName, mutable_statistics());
}

}  // namespace lookahead
