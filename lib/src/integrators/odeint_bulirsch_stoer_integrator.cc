#include "lookahead/integrators/odeint_bulirsch_stoer_integrator.h"

#include "odeint_adaptive_path.h"

namespace lookahead {
namespace {

constexpr const char* kName = "odeint-bulirsch-stoer";

// odeint's bulirsch_stoer with its own error checker (odeint's default norm over every
// component, the same formula as PrefixErrorChecker over all of them). Its order changes from
// step to step; kOrder = 8 only shapes the first step's guess. Reset before every integration,
// so a call does not depend on the ones before it.
struct BulirschStoerScheme {
  using Stepper = boost::numeric::odeint::bulirsch_stoer<
      Vector, double, Vector, double, odeint_detail::OdeintAlgebra,
      odeint_detail::OdeintOperations, odeint_detail::OdeintResizer>;
  static constexpr int kOrder = 8;
  static constexpr bool kFsal = false;
  // bulirsch_stoer(eps_abs, eps_rel, factor_x, factor_dxdt).
  static Stepper Make(double atol, double rtol, const Eigen::Index* /*error_components*/) {
    return Stepper(atol, rtol, 1.0, 1.0);
  }
  static void Reset(Stepper& stepper) { stepper.reset(); }
};

}  // namespace

struct OdeintBulirschStoerIntegrator::Workspace
    : odeint_detail::AdaptiveWorkspace<BulirschStoerScheme> {
  using AdaptiveWorkspace::AdaptiveWorkspace;
};

OdeintBulirschStoerIntegrator::OdeintBulirschStoerIntegrator(const Options& options)
    : Integrator(kName), options_(options) {
  constexpr const char* kContext = "OdeintBulirschStoerIntegrator::Options";
  ValidateOdeintAdaptiveOptions(kContext, options_);
  if (!options_.sensitivity_error_control) {
    ThrowInvalidArgument(kContext, "sensitivity_error_control", "false",
                         "true (odeint's bulirsch_stoer controls the error of the whole "
                         "augmented state)");
  }
  workspace_ = std::make_unique<Workspace>(options_.atol, options_.rtol);
}

OdeintBulirschStoerIntegrator::~OdeintBulirschStoerIntegrator() = default;

std::unique_ptr<Integrator> OdeintBulirschStoerIntegrator::Clone() const {
  return std::make_unique<OdeintBulirschStoerIntegrator>(options_);
}

void OdeintBulirschStoerIntegrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                              const VectorConstRef& u, VectorRef x) {
  odeint_detail::AdvanceState(*workspace_, system, t0, t1, u, x, options_, kName,
                              mutable_statistics());
}

void OdeintBulirschStoerIntegrator::DoAdvanceWithSensitivities(const OdeSystem& system,
                                                               double t0, double t1,
                                                               const VectorConstRef& u,
                                                               VectorRef x, MatrixRef dx_dx0,
                                                               MatrixRef dx_du) {
  odeint_detail::AdvanceAugmented(*workspace_, system, t0, t1, u, x, dx_dx0, dx_du, options_,
                                  kName, mutable_statistics());
}

}  // namespace lookahead
