#include "lookahead/integrators/odeint_dopri5_integrator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "odeint_augmented_system.h"

namespace lookahead {
namespace {

constexpr const char* kName = "odeint-dopri5";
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
  using algebra_type = odeint_detail::OdeintAlgebra;
  using operations_type = odeint_detail::OdeintOperations;

  // error_components points into the workspace, set before every call.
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

using ErrorStepper = boost::numeric::odeint::runge_kutta_dopri5<
    Vector, double, Vector, double, odeint_detail::OdeintAlgebra, odeint_detail::OdeintOperations,
    odeint_detail::OdeintResizer>;
using StepAdjuster = boost::numeric::odeint::default_step_adjuster<double, double>;
using ControlledStepper = boost::numeric::odeint::controlled_runge_kutta<
    ErrorStepper, PrefixErrorChecker, StepAdjuster, odeint_detail::OdeintResizer,
    boost::numeric::odeint::explicit_error_stepper_fsal_tag>;

std::string IntervalDetail(double t0, double t1) {
  return "Advance from t0 = " + FormatNumber(t0) + " to t1 = " + FormatNumber(t1);
}

// One adaptive integration path (the state alone, or the augmented state) with its own stepper
// and buffers, so alternating Advance and AdvanceWithSensitivities does not resize them.
struct AdaptivePath {
  // controlled_runge_kutta takes (error checker, step adjuster, stepper); the checker takes
  // atol before rtol, the order of odeint's make_controlled and default_error_checker.
  AdaptivePath(double atol, double rtol)
      : stepper(PrefixErrorChecker(atol, rtol, &error_components), StepAdjuster(), ErrorStepper()) {
  }
  // The checker points at error_components: never copied or moved.
  AdaptivePath(const AdaptivePath&) = delete;
  AdaptivePath& operator=(const AdaptivePath&) = delete;

  Eigen::Index error_components = 0;  // declared before the stepper that points at it
  ControlledStepper stepper;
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
double WeightedNorm(const Vector& v, const Vector& z0, Eigen::Index m, double atol, double rtol) {
  double norm = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    norm = std::max(norm, std::abs(v[i]) / (atol + rtol * std::abs(z0[i])));
  }
  return norm;
}

// Adaptive dopri5 from t0 to t1 on z, with z' = system(z, t). Starting step by the rule of
// Hairer, Norsett, Wanner (I, II.4): h0 from |z0| / |z0'|, h1 from a second derivative
// estimate, h = min(100 h0, h1) (order 5). Then try_step until t1, the last step clipped to
// land on t1 exactly. Counts accepted and rejected steps.
template <class System>
void IntegrateAdaptive(AdaptivePath& path, System system, double t0, double t1,
                       const OdeintDopri5Integrator::Options& options,
                       IntegratorStatistics& statistics) {
  path.Resize(path.z.size());
  Vector& z = path.z;
  Vector& derivative = path.derivative;
  const Eigen::Index error_components = path.error_components;
  const double atol = options.atol;
  const double rtol = options.rtol;
  const double length = t1 - t0;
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
  const double h1 = d12 <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / d12, 1.0 / 5.0);
  double dt = std::min({100.0 * h0, h1, length});
  if (!std::isfinite(dt) || dt <= 0.0) dt = length;

  // try_step with an explicit derivative: the FSAL derivative at t0 computed above is reused,
  // and each accepted step returns the derivative at its end.
  double t = t0;
  long attempts = 0;
  while (t < t1) {
    if (attempts >= options.max_steps) {
      throw SolverError(kName, "MAX_STEPS_EXCEEDED", 0, t, dt,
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
    const auto result = path.stepper.try_step(system, z, derivative, t_step, dt_step);
    if (result == boost::numeric::odeint::success) {
      ++statistics.steps;
      const double taken = dt;
      t = last ? t1 : t_step;
      dt = dt_step;
      if (!z.allFinite()) {
        throw SolverError(kName, "NON_FINITE_STATE", 0, t, taken,
                          IntervalDetail(t0, t1) + ": the state is not finite after a step");
      }
    } else {
      ++statistics.rejected_steps;
      dt = dt_step;
      if (!(dt >= kStepUnderflow * std::max(1.0, std::abs(t)))) {
        throw SolverError(kName, "STEP_SIZE_UNDERFLOW", 0, t, dt,
                          IntervalDetail(t0, t1) + ": step size below " +
                              FormatNumber(kStepUnderflow) + " * max(1, |t|)");
      }
    }
  }
}

}  // namespace

struct OdeintDopri5Integrator::Workspace {
  Workspace(double atol, double rtol) : state(atol, rtol), augmented(atol, rtol) {}
  AdaptivePath state;
  AdaptivePath augmented;
  odeint_detail::JacobianScratch jacobians;
};

OdeintDopri5Integrator::OdeintDopri5Integrator(const Options& options)
    : Integrator(kName), options_(options) {
  constexpr const char* kContext = "OdeintDopri5Integrator::Options";
  RequirePositive(kContext, "rtol", options_.rtol);
  RequirePositive(kContext, "atol", options_.atol);
  if (options_.max_steps < 1) {
    ThrowInvalidArgument(kContext, "max_steps", std::to_string(options_.max_steps), ">= 1");
  }
  workspace_ = std::make_unique<Workspace>(options_.atol, options_.rtol);
}

OdeintDopri5Integrator::~OdeintDopri5Integrator() = default;

std::unique_ptr<Integrator> OdeintDopri5Integrator::Clone() const {
  return std::make_unique<OdeintDopri5Integrator>(options_);
}

void OdeintDopri5Integrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                       const VectorConstRef& u, VectorRef x) {
  AdaptivePath& path = workspace_->state;
  path.z = x;  // reallocates only when the dimension changes
  path.error_components = x.size();
  IntegrateAdaptive(path, odeint_detail::StateRightHandSide(system, u, mutable_statistics()), t0,
                    t1, options_, mutable_statistics());
  x = path.z;
}

void OdeintDopri5Integrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                        double t1, const VectorConstRef& u,
                                                        VectorRef x, MatrixRef dx_dx0,
                                                        MatrixRef dx_du) {
  Workspace& workspace = *workspace_;
  AdaptivePath& path = workspace.augmented;
  const Eigen::Index k = u.size();
  workspace.jacobians.Resize(x.size(), k);
  odeint_detail::InitializeAugmentedState(x, k, path.z);
  // Without sensitivity error control only x (the first n entries) enters the error norm; the
  // sensitivities are still advanced by the same accepted steps.
  path.error_components = options_.sensitivity_error_control ? path.z.size() : x.size();
  IntegrateAdaptive(
      path,
      odeint_detail::AugmentedRightHandSide(system, u, workspace.jacobians, mutable_statistics()),
      t0, t1, options_, mutable_statistics());
  odeint_detail::ExtractAugmentedState(path.z, x, dx_dx0, dx_du);
}

}  // namespace lookahead
