// odeint's adaptive steppers behind the Integrator interface: odeint-dopri5, odeint-rk78
// (runge_kutta_fehlberg78) and odeint-bulirsch-stoer, three thin classes over one adaptive path
// (odeint_adaptive_path.h). One file, so that odeint's headers and the path's common code are
// compiled once for the three.
#include "lookahead/integrators/odeint_bulirsch_stoer_integrator.h"
#include "lookahead/integrators/odeint_dopri5_integrator.h"
#include "lookahead/integrators/odeint_fehlberg78_integrator.h"

#include "odeint_adaptive_path.h"

namespace lookahead {
namespace {

constexpr const char* kDopri5Name = "odeint-dopri5";

using Dopri5Scheme = odeint_detail::ControlledRungeKuttaScheme<
    boost::numeric::odeint::runge_kutta_dopri5<Vector, double, Vector, double,
                                               odeint_detail::OdeintAlgebra,
                                               odeint_detail::OdeintOperations,
                                               odeint_detail::OdeintResizer>,
    5>;

constexpr const char* kFehlberg78Name = "odeint-rk78";

using Fehlberg78Scheme = odeint_detail::ControlledRungeKuttaScheme<
    boost::numeric::odeint::runge_kutta_fehlberg78<Vector, double, Vector, double,
                                                   odeint_detail::OdeintAlgebra,
                                                   odeint_detail::OdeintOperations,
                                                   odeint_detail::OdeintResizer>,
    8>;

constexpr const char* kBulirschStoerName = "odeint-bulirsch-stoer";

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

struct OdeintDopri5Integrator::Workspace : odeint_detail::AdaptiveWorkspace<Dopri5Scheme> {
  using AdaptiveWorkspace::AdaptiveWorkspace;
};

OdeintDopri5Integrator::OdeintDopri5Integrator(const Options& options)
    : Integrator(kDopri5Name), options_(options) {
  ValidateOdeintAdaptiveOptions("OdeintDopri5Integrator::Options", options_);
  workspace_ = std::make_unique<Workspace>(options_.atol, options_.rtol);
}

OdeintDopri5Integrator::~OdeintDopri5Integrator() = default;

std::unique_ptr<Integrator> OdeintDopri5Integrator::Clone() const {
  return std::make_unique<OdeintDopri5Integrator>(options_);
}

void OdeintDopri5Integrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                       const VectorConstRef& u, VectorRef x) {
  odeint_detail::AdvanceState(*workspace_, system, t0, t1, u, x, options_, kDopri5Name,
                              mutable_statistics());
}

void OdeintDopri5Integrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                        double t1, const VectorConstRef& u,
                                                        VectorRef x, MatrixRef dx_dx0,
                                                        MatrixRef dx_du) {
  odeint_detail::AdvanceAugmented(*workspace_, system, t0, t1, u, x, dx_dx0, dx_du, options_,
                                  kDopri5Name, mutable_statistics());
}

struct OdeintFehlberg78Integrator::Workspace : odeint_detail::AdaptiveWorkspace<Fehlberg78Scheme> {
  using AdaptiveWorkspace::AdaptiveWorkspace;
};

OdeintFehlberg78Integrator::OdeintFehlberg78Integrator(const Options& options)
    : Integrator(kFehlberg78Name), options_(options) {
  ValidateOdeintAdaptiveOptions("OdeintFehlberg78Integrator::Options", options_);
  workspace_ = std::make_unique<Workspace>(options_.atol, options_.rtol);
}

OdeintFehlberg78Integrator::~OdeintFehlberg78Integrator() = default;

std::unique_ptr<Integrator> OdeintFehlberg78Integrator::Clone() const {
  return std::make_unique<OdeintFehlberg78Integrator>(options_);
}

void OdeintFehlberg78Integrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                           const VectorConstRef& u, VectorRef x) {
  odeint_detail::AdvanceState(*workspace_, system, t0, t1, u, x, options_, kFehlberg78Name,
                              mutable_statistics());
}

void OdeintFehlberg78Integrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                            double t1, const VectorConstRef& u,
                                                            VectorRef x, MatrixRef dx_dx0,
                                                            MatrixRef dx_du) {
  odeint_detail::AdvanceAugmented(*workspace_, system, t0, t1, u, x, dx_dx0, dx_du, options_,
                                  kFehlberg78Name, mutable_statistics());
}

struct OdeintBulirschStoerIntegrator::Workspace
    : odeint_detail::AdaptiveWorkspace<BulirschStoerScheme> {
  using AdaptiveWorkspace::AdaptiveWorkspace;
};

OdeintBulirschStoerIntegrator::OdeintBulirschStoerIntegrator(const Options& options)
    : Integrator(kBulirschStoerName), options_(options) {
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
  odeint_detail::AdvanceState(*workspace_, system, t0, t1, u, x, options_, kBulirschStoerName,
                              mutable_statistics());
}

void OdeintBulirschStoerIntegrator::DoAdvanceWithSensitivities(const OdeSystem& system,
                                                               double t0, double t1,
                                                               const VectorConstRef& u,
                                                               VectorRef x, MatrixRef dx_dx0,
                                                               MatrixRef dx_du) {
  odeint_detail::AdvanceAugmented(*workspace_, system, t0, t1, u, x, dx_dx0, dx_du, options_,
                                  kBulirschStoerName, mutable_statistics());
}

}  // namespace lookahead
