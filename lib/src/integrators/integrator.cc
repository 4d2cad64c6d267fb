#include "lookahead/integrators/integrator.h"

#include <cmath>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

// Every scheme reports a state that left the floating-point range the same way (cheap: one
// pass over n numbers per call, outside the hot loop).
void RequireFiniteResult(const std::string& scheme, double t1, const VectorConstRef& x) {
  if (!x.allFinite()) {
    throw SolverError(scheme, "NON_FINITE_STATE", 0, t1, 0.0,
                      "the state is not finite at the end of the interval");
  }
}

}  // namespace

void Integrator::Validate(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                          const VectorRef& x) const {
  // The fast path builds no message (no allocation per call); only a failure names the argument.
  if (std::isfinite(t0) && std::isfinite(t1) && t1 >= t0 && x.size() == system.state_dimension() &&
      u.size() == system.input_dimension() && x.allFinite() && u.allFinite()) {
    return;
  }
  const std::string context = "Integrator " + name_ + " Advance";
  RequireFinite(context, "t0", t0);
  RequireFinite(context, "t1", t1);
  if (t1 < t0) {
    ThrowInvalidArgument(context, "t1", FormatNumber(t1), ">= t0 = " + FormatNumber(t0));
  }
  RequireDimension(context, "x", x.size(), system.state_dimension());
  RequireDimension(context, "u", u.size(), system.input_dimension());
  RequireFinite(context, "x", x);
  RequireFinite(context, "u", u);
}

void Integrator::Advance(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                         VectorRef x) {
  Validate(system, t0, t1, u, x);
  if (t1 == t0) return;
  ++statistics_.calls;
  DoAdvance(system, t0, t1, u, x);
  RequireFiniteResult(name_, t1, x);
}

void Integrator::AdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                          const VectorConstRef& u, VectorRef x,
                                          MatrixRef dx_dx0, MatrixRef dx_du) {
  Validate(system, t0, t1, u, x);
  const Eigen::Index n = system.state_dimension();
  const Eigen::Index k = system.input_dimension();
  if (dx_dx0.rows() != n || dx_dx0.cols() != n || dx_du.rows() != n || dx_du.cols() != k) {
    const std::string context = "Integrator " + name() + " AdvanceWithSensitivities";
    RequireShape(context, "dx_dx0", dx_dx0, n, n);
    RequireShape(context, "dx_du", dx_du, n, k);
  }
  if (t1 == t0) {
    dx_dx0.setIdentity();
    dx_du.setZero();
    return;
  }
  ++statistics_.calls;
  DoAdvanceWithSensitivities(system, t0, t1, u, x, dx_dx0, dx_du);
  RequireFiniteResult(name(), t1, x);
}

void Integrator::AdvanceWithInputSensitivity(const OdeSystem& system, double t0, double t1,
                                             const VectorConstRef& u, VectorRef x,
                                             MatrixRef dx_du) {
  Validate(system, t0, t1, u, x);
  const Eigen::Index n = system.state_dimension();
  const Eigen::Index k = system.input_dimension();
  if (dx_du.rows() != n || dx_du.cols() != k) {
    RequireShape("Integrator " + name() + " AdvanceWithInputSensitivity", "dx_du", dx_du, n, k);
  }
  if (t1 == t0) {
    dx_du.setZero();
    return;
  }
  ++statistics_.calls;
  DoAdvanceWithInputSensitivity(system, t0, t1, u, x, dx_du);
  RequireFiniteResult(name(), t1, x);
}

void Integrator::DoAdvanceWithInputSensitivity(const OdeSystem& system, double t0, double t1,
                                               const VectorConstRef& u, VectorRef x,
                                               MatrixRef dx_du) {
  const Eigen::Index n = x.size();
  if (dx_dx0_scratch_.rows() != n) dx_dx0_scratch_.resize(n, n);
  DoAdvanceWithSensitivities(system, t0, t1, u, x, dx_dx0_scratch_, dx_du);
}

}  // namespace lookahead
