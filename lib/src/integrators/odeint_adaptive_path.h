#pragma once
// Private to the adaptive odeint integrators (odeint-dopri5, odeint-rk78,
// odeint-bulirsch-stoer): the error norm restricted to the state, one integration path (a
// stepper with its buffers) and the adaptive loop from t0 to t1 shared by the three schemes.

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_statistics.h"
#include "lookahead/integrators/odeint_adaptive_options.h"
#include "odeint_augmented_system.h"

namespace lookahead::odeint_detail {

// A proposed step below kStepUnderflow * max(1, |t|) is a few ulps of t: the controller cannot
// make progress.
constexpr double kStepUnderflow = 1e-14;

// odeint's default_error_checker norm (a_x = a_dxdt = 1),
//   max_i |err_i| / (atol + rtol (|x_i| + |dt| |x'_i|)),
// restricted to the first error_components entries of the state. The augmented state keeps x
// first, so error_components = n leaves the sensitivities out of the norm while they still
// follow the same steps; error_components = size controls everything. A NaN propagates (odeint
// then accepts the step and the loop reports NON_FINITE_STATE).
class PrefixErrorChecker {
 public:
  using value_type = double;
  using algebra_type = OdeintAlgebra;
  using operations_type = OdeintOperations;

  // error_components points into the path, set before every call.
  PrefixErrorChecker(double atol, double rtol, const Eigen::Index* error_components)
      : atol_(atol), rtol_(rtol), error_components_(error_components) {}

  template <class State, class Deriv, class Err, class Time>
  double error(algebra_type& /*algebra*/, const State& x_old, const Deriv& dxdt_old, Err& x_err,
               Time dt) const {
    const double abs_dt = std::abs(dt);
    double max_error = 0.0;
    for (Eigen::Index i = 0; i < *error_components_; ++i) {
      const double scale = atol_ + rtol_ * (std::abs(x_old[i]) + abs_dt * std::abs(dxdt_old[i]));
      const double error = std::abs(x_err[i]) / scale;
      if (std::isnan(error)) return error;
      max_error = std::max(max_error, error);
    }
    return max_error;
  }

 private:
  double atol_;
  double rtol_;
  const Eigen::Index* error_components_;
};

using StepAdjuster = boost::numeric::odeint::default_step_adjuster<double, double>;

// A controlled Runge-Kutta pair under PrefixErrorChecker. kOrder is the order of the
// propagated solution (for the starting step); kFsal: the pair reuses its last stage.
template <class ErrorStepper, int kOrderOfScheme>
struct ControlledRungeKuttaScheme {
  using Stepper = boost::numeric::odeint::controlled_runge_kutta<
      ErrorStepper, PrefixErrorChecker, StepAdjuster, OdeintResizer,
      typename ErrorStepper::stepper_category>;
  static constexpr int kOrder = kOrderOfScheme;
  static constexpr bool kFsal =
      std::is_same_v<typename ErrorStepper::stepper_category,
                     boost::numeric::odeint::explicit_error_stepper_fsal_tag>;
  // controlled_runge_kutta takes (error checker, step adjuster, stepper); the checker takes
  // atol before rtol, the order of odeint's make_controlled and default_error_checker.
  static Stepper Make(double atol, double rtol, const Eigen::Index* error_components) {
    return Stepper(PrefixErrorChecker(atol, rtol, error_components), StepAdjuster(),
                   ErrorStepper());
  }
  static void Reset(Stepper& /*stepper*/) {}
};

// One adaptive integration path (the state alone, or the augmented state) with its own stepper
// and buffers, so alternating Advance and AdvanceWithSensitivities does not resize them.
template <class Scheme>
struct AdaptivePath {
  AdaptivePath(double atol, double rtol) : stepper(Scheme::Make(atol, rtol, &error_components)) {}
  // The checker points at error_components: never copied or moved.
  AdaptivePath(const AdaptivePath&) = delete;
  AdaptivePath& operator=(const AdaptivePath&) = delete;

  Eigen::Index error_components = 0;  // declared before the stepper that points at it
  typename Scheme::Stepper stepper;
  Vector z;                 // x, or (x, vec(dx/dx0), vec(dx/du))
  Vector derivative;        // z' at the current point (the FSAL derivative)
  Vector probe_state;       // z0 + h0 z0' for the starting step
  Vector probe_derivative;  // z'(t0 + h0, z0 + h0 z0')

  void Resize(Eigen::Index size) {
    if (derivative.size() != size) derivative.resize(size);
    if (probe_state.size() != size) probe_state.resize(size);
    if (probe_derivative.size() != size) probe_derivative.resize(size);
  }
};

// Weighted max norm over the first m entries, weights atol + rtol |z0_i|.
inline double WeightedNorm(const Vector& v, const Vector& z0, Eigen::Index m, double atol,
                           double rtol) {
  double norm = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    norm = std::max(norm, std::abs(v[i]) / (atol + rtol * std::abs(z0[i])));
  }
  return norm;
}

inline std::string IntervalDetail(double t0, double t1) {
  return "Advance from t0 = " + FormatNumber(t0) + " to t1 = " + FormatNumber(t1);
}

// Starting step by the rule of Hairer, Norsett, Wanner (I, II.4): h0 from |z0| / |z0'|, h1
// from a second derivative estimate, h = min(100 h0, h1) for a scheme of order kOrder. Leaves
// z' at t0 in path.derivative.
template <class Scheme, class System>
double StartingStep(AdaptivePath<Scheme>& path, System& system, double t0, double length,
                    const OdeintAdaptiveOptions& options) {
  const Vector& z = path.z;
  Vector& derivative = path.derivative;
  const Eigen::Index error_components = path.error_components;
  const double atol = options.atol;
  const double rtol = options.rtol;
  system(z, derivative, t0);
  const double d0 = WeightedNorm(z, z, error_components, atol, rtol);
  const double d1 = WeightedNorm(derivative, z, error_components, atol, rtol);
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, length);
  path.probe_state = z + h0 * derivative;
  system(path.probe_state, path.probe_derivative, t0 + h0);
  path.probe_derivative -= derivative;
  const double d2 = WeightedNorm(path.probe_derivative, z, error_components, atol, rtol) / h0;
  const double d12 = std::max(d1, d2);
  const double h1 = d12 <= 1e-15 ? std::max(1e-6, 1e-3 * h0)
                                 : std::pow(0.01 / d12, 1.0 / static_cast<double>(Scheme::kOrder));
  double dt = std::min({100.0 * h0, h1, length});
  if (!std::isfinite(dt) || dt <= 0.0) dt = length;
  return dt;
}

// Adaptive steps from t0 to t1 on path.z, with z' = system(z, t): the starting step, then
// try_step until t1, the last step clipped to land on t1 exactly. Counts accepted and
// rejected steps; `scheme` names the integrator in a SolverError.
template <class Scheme, class System>
void IntegrateAdaptive(AdaptivePath<Scheme>& path, System system, double t0, double t1,
                       const OdeintAdaptiveOptions& options, const char* scheme,
                       IntegratorStatistics& statistics) {
  path.Resize(path.z.size());
  Scheme::Reset(path.stepper);
  Vector& z = path.z;
  double dt = StartingStep(path, system, t0, t1 - t0, options);

  // An FSAL pair's try_step takes the derivative explicitly: the one at t0 computed above is
  // reused, and each accepted step returns the derivative at its end.
  double t = t0;
  long attempts = 0;
  while (t < t1) {
    if (attempts >= options.max_steps) {
      throw SolverError(scheme, "MAX_STEPS_EXCEEDED", 0, t, dt,
                        IntervalDetail(t0, t1) + ": more than max_steps = " +
                            std::to_string(options.max_steps) + " steps");
    }
    ++attempts;
    // Clip the last step onto t1; a remainder below the underflow size is absorbed into this
    // step rather than left as a sliver.
    const double remaining = t1 - t;
    const bool last =
        dt >= remaining || remaining - dt <= kStepUnderflow * std::max(1.0, std::abs(t1));
    if (last) dt = remaining;
    double t_step = t;
    double dt_step = dt;
    boost::numeric::odeint::controlled_step_result result;
    if constexpr (Scheme::kFsal) {
      result = path.stepper.try_step(system, z, path.derivative, t_step, dt_step);
    } else {
      result = path.stepper.try_step(system, z, t_step, dt_step);
    }
    if (result == boost::numeric::odeint::success) {
      ++statistics.steps;
      const double taken = dt;
      t = last ? t1 : t_step;
      dt = dt_step;
      if (!z.allFinite()) {
        throw SolverError(scheme, "NON_FINITE_STATE", 0, t, taken,
                          IntervalDetail(t0, t1) + ": the state is not finite after a step");
      }
    } else {
      ++statistics.rejected_steps;
      dt = dt_step;
      if (!(dt >= kStepUnderflow * std::max(1.0, std::abs(t)))) {
        throw SolverError(scheme, "STEP_SIZE_UNDERFLOW", 0, t, dt,
                          IntervalDetail(t0, t1) + ": step size below " +
                              FormatNumber(kStepUnderflow) + " * max(1, |t|)");
      }
    }
  }
}

// The state path and the augmented path of one integrator, and the Jacobian scratch.
template <class Scheme>
struct AdaptiveWorkspace {
  AdaptiveWorkspace(double atol, double rtol) : state(atol, rtol), augmented(atol, rtol) {}
  AdaptivePath<Scheme> state;
  AdaptivePath<Scheme> augmented;
  JacobianScratch jacobians;
};

// x' = f alone over [t0, t1] on the workspace's state path.
template <class Scheme>
void AdvanceState(AdaptiveWorkspace<Scheme>& workspace, const OdeSystem& system, double t0,
                  double t1, const VectorConstRef& u, VectorRef x,
                  const OdeintAdaptiveOptions& options, const char* scheme,
                  IntegratorStatistics& statistics) {
  AdaptivePath<Scheme>& path = workspace.state;
  path.z = x;  // reallocates only when the dimension changes
  path.error_components = x.size();
  IntegrateAdaptive(path, StateRightHandSide(system, u, statistics), t0, t1, options, scheme,
                    statistics);
  x = path.z;
}

// The augmented system (x, dx/dx0, dx/du) over [t0, t1]. Without sensitivity error control
// only x (the first n entries) enters the error norm; the sensitivities are still advanced by
// the same accepted steps.
template <class Scheme>
void AdvanceAugmented(AdaptiveWorkspace<Scheme>& workspace, const OdeSystem& system, double t0,
                      double t1, const VectorConstRef& u, VectorRef x, MatrixRef dx_dx0,
                      MatrixRef dx_du, const OdeintAdaptiveOptions& options, const char* scheme,
                      IntegratorStatistics& statistics) {
  AdaptivePath<Scheme>& path = workspace.augmented;
  const Eigen::Index k = u.size();
  workspace.jacobians.Resize(x.size(), k);
  InitializeAugmentedState(x, k, path.z);
  path.error_components = options.sensitivity_error_control ? path.z.size() : x.size();
  IntegrateAdaptive(path, AugmentedRightHandSide(system, u, workspace.jacobians, statistics), t0,
                    t1, options, scheme, statistics);
  ExtractAugmentedState(path.z, x, dx_dx0, dx_du);
}

}  // namespace lookahead::odeint_detail
