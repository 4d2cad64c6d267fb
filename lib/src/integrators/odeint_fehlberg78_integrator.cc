#include "lookahead/integrators/odeint_fehlberg78_integrator.h"

#include "odeint_adaptive_path.h"

namespace lookahead {
namespace {

constexpr const char* kName = "odeint-rk78";

using Scheme = odeint_detail::ControlledRungeKuttaScheme<
    boost::numeric::odeint::runge_kutta_fehlberg78<Vector, double, Vector, double,
                                                   odeint_detail::OdeintAlgebra,
                                                   odeint_detail::OdeintOperations,
                                                   odeint_detail::OdeintResizer>,
    8>;

}  // namespace

struct OdeintFehlberg78Integrator::Workspace : odeint_detail::AdaptiveWorkspace<Scheme> {
  using AdaptiveWorkspace::AdaptiveWorkspace;
};

OdeintFehlberg78Integrator::OdeintFehlberg78Integrator(const Options& options)
    : Integrator(kName), options_(options) {
  ValidateOdeintAdaptiveOptions("OdeintFehlberg78Integrator::Options", options_);
  workspace_ = std::make_unique<Workspace>(options_.atol, options_.rtol);
}

OdeintFehlberg78Integrator::~OdeintFehlberg78Integrator() = default;

std::unique_ptr<Integrator> OdeintFehlberg78Integrator::Clone() const {
  return std::make_unique<OdeintFehlberg78Integrator>(options_);
}

void OdeintFehlberg78Integrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                           const VectorConstRef& u, VectorRef x) {
  odeint_detail::AdvanceState(*workspace_, system, t0, t1, u, x, options_, kName,
                              mutable_statistics());
}

void OdeintFehlberg78Integrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                            double t1, const VectorConstRef& u,
                                                            VectorRef x, MatrixRef dx_dx0,
                                                            MatrixRef dx_du) {
  odeint_detail::AdvanceAugmented(*workspace_, system, t0, t1, u, x, dx_dx0, dx_du, options_,
                                  kName, mutable_statistics());
}

}  // namespace lookahead
