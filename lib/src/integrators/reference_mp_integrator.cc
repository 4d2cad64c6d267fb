// reference-mp: controlled Fehlberg 7(8) in cpp_bin_float_50 with the augmented variational
// system. One of the two files of the library that instantiate Boost.Multiprecision (the other
// is systems/extended_precision_models.cc).
#include "lookahead/integrators/reference_mp_integrator.h"

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/extended_precision_flow.h"
#include "lookahead/systems/plant.h"

namespace lookahead {
namespace {

namespace odeint = boost::numeric::odeint;

constexpr const char* kName = "reference-mp";
// Order of the Fehlberg 7(8) pair's propagated solution, for the starting step.
constexpr int kOrder = 8;

using State = std::vector<ExtendedReal>;

// odeint's default error norm (a_x = a_dxdt = 1) restricted to the first error_components
// entries, as in odeint-dopri5: max_i |err_i| / (atol + rtol (|x_i| + |dt| |x'_i|)). The
// augmented state keeps x first, so error_components = n leaves the sensitivities out.
class PrefixErrorChecker {
 public:
  using value_type = ExtendedReal;
  using algebra_type = odeint::range_algebra;
  using operations_type = odeint::default_operations;

  PrefixErrorChecker(const ExtendedReal& atol, const ExtendedReal& rtol,
                     std::size_t error_components)
      : atol_(atol), rtol_(rtol), error_components_(error_components) {}

  template <class StateIn, class DerivIn, class Err, class Time>
  ExtendedReal error(algebra_type& /*algebra*/, const StateIn& x_old, const DerivIn& dxdt_old,
                     Err& x_err, Time dt) const {
    const ExtendedReal abs_dt = abs(ExtendedReal(dt));
    ExtendedReal max_error = 0;
    for (std::size_t i = 0; i < error_components_; ++i) {
      const ExtendedReal scale = atol_ + rtol_ * (abs(x_old[i]) + abs_dt * abs(dxdt_old[i]));
      const ExtendedReal error = abs(x_err[i]) / scale;
      if ((boost::multiprecision::isnan)(error)) return error;
      max_error = std::max(max_error, error);
    }
    return max_error;
  }

 private:
  ExtendedReal atol_;
  ExtendedReal rtol_;
  std::size_t error_components_;
};

using ErrorStepper =
    odeint::runge_kutta_fehlberg78<State, ExtendedReal, State, ExtendedReal, odeint::range_algebra,
                                   odeint::default_operations, odeint::initially_resizer>;
using ControlledStepper =
    odeint::controlled_runge_kutta<ErrorStepper, PrefixErrorChecker,
                                   odeint::default_step_adjuster<ExtendedReal, ExtendedReal>,
                                   odeint::initially_resizer, odeint::explicit_error_stepper_tag>;

// Scratch of the right-hand side (odeint copies the system object by value).
struct RhsScratch {
  ExtendedVector x, xdot;
  ExtendedMatrix dfdx, dfdu, sensitivities_dot;
};

// z = (x, vec(W)), W = [dx/dx0 | dx/du] (kFull), dx/du (kInputOnly) or nothing (kNone), column
// major; z' = (f, df/dx W + [0 | df/du]) (or + df/du for dx/du alone).
class AugmentedRhs {
 public:
  AugmentedRhs(const ExtendedPrecisionModel& model, const ExtendedVector& u,
               FlowSensitivities sensitivities, RhsScratch& scratch,
               IntegratorStatistics& statistics)
      : model_(&model), u_(&u), sensitivities_(sensitivities), scratch_(&scratch),
        statistics_(&statistics) {}

  Eigen::Index columns() const {
    const Eigen::Index n = model_->state_dimension();
    const Eigen::Index k = model_->input_dimension();
    switch (sensitivities_) {
      case FlowSensitivities::kNone: return 0;
      case FlowSensitivities::kInputOnly: return k;
      case FlowSensitivities::kFull: return n + k;
    }
    return 0;
  }

  void operator()(const State& z, State& zdot, const ExtendedReal& t) const {
    const Eigen::Index n = model_->state_dimension();
    const Eigen::Index k = model_->input_dimension();
    RhsScratch& s = *scratch_;
    for (Eigen::Index i = 0; i < n; ++i) s.x[i] = z[i];
    ++statistics_->rhs_evaluations;
    if (sensitivities_ == FlowSensitivities::kNone) {
      model_->Dynamics(t, s.x, *u_, s.xdot);
      for (Eigen::Index i = 0; i < n; ++i) zdot[i] = s.xdot[i];
      return;
    }
    model_->DynamicsAndJacobians(t, s.x, *u_, s.xdot, s.dfdx, s.dfdu);
    ++statistics_->jacobian_evaluations;
    ++statistics_->sensitivity_rhs_evaluations;
    const Eigen::Index m = columns();
    const Eigen::Map<const ExtendedMatrix> sensitivities(z.data() + n, n, m);
    s.sensitivities_dot.noalias() = s.dfdx * sensitivities;
    if (sensitivities_ == FlowSensitivities::kFull) {
      s.sensitivities_dot.rightCols(k) += s.dfdu;
    } else {
      s.sensitivities_dot += s.dfdu;
    }
    for (Eigen::Index i = 0; i < n; ++i) zdot[i] = s.xdot[i];
    std::copy(s.sensitivities_dot.data(), s.sensitivities_dot.data() + n * m, zdot.begin() + n);
  }

 private:
  const ExtendedPrecisionModel* model_;
  const ExtendedVector* u_;
  FlowSensitivities sensitivities_;
  RhsScratch* scratch_;
  IntegratorStatistics* statistics_;
};

// Weighted max norm over the first m entries, weights atol + rtol |z0_i|.
ExtendedReal WeightedNorm(const State& v, const State& z0, std::size_t m,
                          const ExtendedReal& atol, const ExtendedReal& rtol) {
  ExtendedReal norm = 0;
  for (std::size_t i = 0; i < m; ++i) norm = std::max(norm, ExtendedReal(abs(v[i]) / (atol + rtol * abs(z0[i]))));
  return norm;
}

// The starting step of Hairer, Norsett, Wanner (I, II.4), as odeint-dopri5 but for order 8.
ExtendedReal StartingStep(const AugmentedRhs& rhs, const State& z, const ExtendedReal& t0,
                          const ExtendedReal& length, std::size_t error_components,
                          const ExtendedReal& atol, const ExtendedReal& rtol) {
  State f0(z.size()), probe(z.size()), f1(z.size());
  rhs(z, f0, t0);
  const ExtendedReal d0 = WeightedNorm(z, z, error_components, atol, rtol);
  const ExtendedReal d1 = WeightedNorm(f0, z, error_components, atol, rtol);
  ExtendedReal h0 = (d0 < 1e-5 || d1 < 1e-5) ? ExtendedReal(1e-6) : ExtendedReal(0.01 * d0 / d1);
  h0 = std::min(h0, length);
  for (std::size_t i = 0; i < z.size(); ++i) probe[i] = z[i] + h0 * f0[i];
  rhs(probe, f1, t0 + h0);
  for (std::size_t i = 0; i < z.size(); ++i) f1[i] -= f0[i];
  const ExtendedReal d2 = WeightedNorm(f1, z, error_components, atol, rtol) / h0;
  const ExtendedReal d12 = std::max(d1, d2);
  const ExtendedReal h1 = d12 <= 1e-15 ? std::max(ExtendedReal(1e-6), ExtendedReal(1e-3 * h0))
                                       : ExtendedReal(pow(0.01 / d12, ExtendedReal(1) / kOrder));
  return std::min({ExtendedReal(100 * h0), h1, length});
}

std::string IntervalDetail(const ExtendedReal& t0, const ExtendedReal& t1) {
  return "Advance from t0 = " + FormatNumber(static_cast<double>(t0)) +
         " to t1 = " + FormatNumber(static_cast<double>(t1));
}

bool AllFinite(const State& z) {
  return std::all_of(z.begin(), z.end(),
                     [](const ExtendedReal& v) { return (boost::multiprecision::isfinite)(v); });
}

// Controlled steps from t0 to t1 on z, the last one clipped onto t1 exactly.
void IntegrateControlled(const AugmentedRhs& rhs, State& z, const ExtendedReal& t0,
                         const ExtendedReal& t1, std::size_t error_components,
                         const ReferenceMpIntegrator::Options& options,
                         IntegratorStatistics& statistics) {
  const ExtendedReal atol = options.atol, rtol = options.rtol;
  ControlledStepper stepper(PrefixErrorChecker(atol, rtol, error_components));
  // A step below this is a few units of the last place of t (cpp_bin_float_50: 5e-51).
  const ExtendedReal underflow = ExtendedReal(1e-45) * std::max(ExtendedReal(1), ExtendedReal(abs(t1)));
  ExtendedReal dt = StartingStep(rhs, z, t0, t1 - t0, error_components, atol, rtol);
  ExtendedReal t = t0;
  long attempts = 0;
  while (t < t1) {
    if (attempts >= options.max_steps) {
      throw SolverError(kName, "MAX_STEPS_EXCEEDED", 0, static_cast<double>(t),
                        static_cast<double>(dt),
                        IntervalDetail(t0, t1) + ": more than max_steps = " +
                            std::to_string(options.max_steps) + " steps");
    }
    ++attempts;
    const ExtendedReal remaining = t1 - t;
    const bool last = dt >= remaining || remaining - dt <= underflow;
    if (last) dt = remaining;
    ExtendedReal t_step = t, dt_step = dt;
    if (stepper.try_step(rhs, z, t_step, dt_step) == odeint::success) {
      ++statistics.steps;
      t = last ? t1 : t_step;
      if (!AllFinite(z)) {
        throw SolverError(kName, "NON_FINITE_STATE", 0, static_cast<double>(t),
                          static_cast<double>(dt),
                          IntervalDetail(t0, t1) + ": the state is not finite after a step");
      }
    } else {
      ++statistics.rejected_steps;
      if (!(dt_step >= underflow)) {
        throw SolverError(kName, "STEP_SIZE_UNDERFLOW", 0, static_cast<double>(t),
                          static_cast<double>(dt_step),
                          IntervalDetail(t0, t1) + ": step size below 1e-45 * max(1, |t1|)");
      }
    }
    dt = dt_step;
  }
}

// All entries of a run, (x, vec(dx/dx0), vec(dx/du)), as one column.
ExtendedMatrix Entries(const ExtendedPrecisionFlow& flow) {
  ExtendedMatrix entries(flow.x.size() + flow.dx_dx0.size() + flow.dx_du.size(), 1);
  Eigen::Index row = 0;
  for (Eigen::Index i = 0; i < flow.x.size(); ++i) entries(row++, 0) = flow.x[i];
  for (Eigen::Index i = 0; i < flow.dx_dx0.size(); ++i) entries(row++, 0) = flow.dx_dx0.data()[i];
  for (Eigen::Index i = 0; i < flow.dx_du.size(); ++i) entries(row++, 0) = flow.dx_du.data()[i];
  return entries;
}

// The model of the system, or std::invalid_argument naming the plant written for double only.
std::shared_ptr<const ExtendedPrecisionModel> RequireModel(const OdeSystem& system) {
  std::shared_ptr<const ExtendedPrecisionModel> model = system.extended_precision_model();
  if (!model) {
    const auto* plant = dynamic_cast<const Plant*>(&system);
    ThrowInvalidArgument(
        "Integrator reference-mp Advance", "system",
        plant ? "plant \"" + plant->name() + "\" (written for double only)"
              : std::string("a system written for double only"),
        "a system with an extended-precision model (OdeSystem::extended_precision_model(): "
        "InvertedPendulumPlant, LtiPlant, an ExpressionPlant, or a FixedSizePlant returning "
        "MakeFixedSizeExtendedPrecisionModel)");
  }
  return model;
}

}  // namespace

ExtendedPrecisionFlow IntegrateExtendedPrecision(const ExtendedPrecisionModel& model,
                                                 const ExtendedReal& t0, const ExtendedReal& t1,
                                                 const ExtendedVector& x0,
                                                 const ExtendedVector& u,
                                                 FlowSensitivities sensitivities,
                                                 const ReferenceMpIntegrator::Options& options) {
  const Eigen::Index n = model.state_dimension();
  const Eigen::Index k = model.input_dimension();
  ExtendedPrecisionFlow flow;
  flow.statistics.calls = 1;
  RhsScratch scratch{ExtendedVector(n), ExtendedVector(n), ExtendedMatrix(n, n),
                     ExtendedMatrix(n, k), ExtendedMatrix()};
  const AugmentedRhs rhs(model, u, sensitivities, scratch, flow.statistics);
  const Eigen::Index m = rhs.columns();
  State z(static_cast<std::size_t>(n + n * m), ExtendedReal(0));
  for (Eigen::Index i = 0; i < n; ++i) z[i] = x0[i];
  // W(t0) = [I | 0] or 0.
  if (sensitivities == FlowSensitivities::kFull) {
    for (Eigen::Index i = 0; i < n; ++i) z[n + i * n + i] = 1;
  }
  const std::size_t error_components =
      options.sensitivity_error_control ? z.size() : static_cast<std::size_t>(n);
  IntegrateControlled(rhs, z, t0, t1, error_components, options, flow.statistics);
  flow.x = Eigen::Map<const ExtendedVector>(z.data(), n);
  const Eigen::Map<const ExtendedMatrix> w(z.data() + n, n, m);
  if (sensitivities == FlowSensitivities::kFull) {
    flow.dx_dx0 = w.leftCols(n);
    flow.dx_du = w.rightCols(k);
  } else if (sensitivities == FlowSensitivities::kInputOnly) {
    flow.dx_du = w;
  }
  return flow;
}

ReferenceMpRuns AdvanceReferenceMp(const ExtendedPrecisionModel& model, const ExtendedReal& t0,
                                   const ExtendedReal& t1, const ExtendedVector& x0,
                                   const ExtendedVector& u, FlowSensitivities sensitivities,
                                   const ReferenceMpIntegrator::Options& options) {
  ReferenceMpRuns runs;
  runs.result = IntegrateExtendedPrecision(model, t0, t1, x0, u, sensitivities, options);
  ReferenceMpIntegrator::Options check = options;
  check.rtol *= options.check_factor;
  check.atol *= options.check_factor;
  runs.check = IntegrateExtendedPrecision(model, t0, t1, x0, u, sensitivities, check);
  runs.relative_difference = ExtendedRelativeDifference(Entries(runs.result), Entries(runs.check));
  return runs;
}

ReferenceMpIntegrator::ReferenceMpIntegrator(const Options& options)
    : Integrator(kName), options_(options) {
  constexpr const char* kContext = "ReferenceMpIntegrator::Options";
  RequirePositive(kContext, "rtol", options_.rtol);
  RequirePositive(kContext, "atol", options_.atol);
  if (options_.max_steps < 1) {
    ThrowInvalidArgument(kContext, "max_steps", std::to_string(options_.max_steps), ">= 1");
  }
  if (!(options_.check_factor > 1.0)) {
    ThrowInvalidArgument(kContext, "check_factor", FormatNumber(options_.check_factor), "> 1");
  }
}

std::unique_ptr<Integrator> ReferenceMpIntegrator::Clone() const {
  return std::make_unique<ReferenceMpIntegrator>(options_);
}

namespace {

// Both runs on the system's model; x (and the sensitivities asked for) rounded into the
// outputs, the difference and the counters of both runs recorded.
template <class WriteSensitivities>
void AdvanceBoth(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                 VectorRef x, FlowSensitivities sensitivities,
                 const ReferenceMpIntegrator::Options& options,
                 ReferenceMpIntegrator::Difference& difference, IntegratorStatistics& statistics,
                 WriteSensitivities write_sensitivities) {
  const std::shared_ptr<const ExtendedPrecisionModel> model = RequireModel(system);
  const ReferenceMpRuns runs =
      AdvanceReferenceMp(*model, ExtendedReal(t0), ExtendedReal(t1), ToExtendedVector(x),
                         ToExtendedVector(u), sensitivities, options);
  x = ToDoubleVector(runs.result.x);
  write_sensitivities(runs.result);
  difference.x = ToDoubleVector(ExtendedVector(runs.result.x - runs.check.x));
  difference.dx_dx0 = ToDoubleMatrix(ExtendedMatrix(runs.result.dx_dx0 - runs.check.dx_dx0));
  difference.dx_du = ToDoubleMatrix(ExtendedMatrix(runs.result.dx_du - runs.check.dx_du));
  for (const ExtendedPrecisionFlow* run : {&runs.result, &runs.check}) {
    IntegratorStatistics work = run->statistics;
    work.calls = 0;  // the Integrator face counts the call
    statistics += work;
  }
  statistics.error_estimate = std::max(statistics.error_estimate, runs.relative_difference);
}

}  // namespace

void ReferenceMpIntegrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                      const VectorConstRef& u, VectorRef x) {
  AdvanceBoth(system, t0, t1, u, x, FlowSensitivities::kNone, options_, difference_,
              mutable_statistics(), [](const ExtendedPrecisionFlow&) {});
}

void ReferenceMpIntegrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0,
                                                       double t1, const VectorConstRef& u,
                                                       VectorRef x, MatrixRef dx_dx0,
                                                       MatrixRef dx_du) {
  AdvanceBoth(system, t0, t1, u, x, FlowSensitivities::kFull, options_, difference_,
              mutable_statistics(), [&](const ExtendedPrecisionFlow& flow) {
                dx_dx0 = ToDoubleMatrix(flow.dx_dx0);
                dx_du = ToDoubleMatrix(flow.dx_du);
              });
}

void ReferenceMpIntegrator::DoAdvanceWithInputSensitivity(const OdeSystem& system, double t0,
                                                          double t1, const VectorConstRef& u,
                                                          VectorRef x, MatrixRef dx_du) {
  AdvanceBoth(system, t0, t1, u, x, FlowSensitivities::kInputOnly, options_, difference_,
              mutable_statistics(),
              [&](const ExtendedPrecisionFlow& flow) { dx_du = ToDoubleMatrix(flow.dx_du); });
}

}  // namespace lookahead
