#include "lookahead/analysis/discrete_step_jacobian.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/core/validation.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/interval_integrators.h"

namespace lookahead {

LoopScheme LoopSchemeForIntegrator(const std::string& integrator_name) {
  return IntegratorEntryOf(integrator_name).loop_scheme;  // an unknown name lists the valid ones
}

std::complex<double> StabilityFunction(LoopScheme scheme, std::complex<double> z) {
  switch (scheme) {
    case LoopScheme::kContinuous:
      return std::exp(z);
    case LoopScheme::kEuler:
      return 1.0 + z;
    case LoopScheme::kRungeKutta4:
      // 1 + z + z^2/2 + z^3/6 + z^4/24 by Horner.
      return 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)));
  }
  return {std::nan(""), std::nan("")};
}

Matrix DiscreteStepJacobian(const LoopDiscretization& loop, const MatrixConstRef& jacobian) {
  constexpr const char* kContext = "DiscreteStepJacobian";
  if (loop.scheme == LoopScheme::kContinuous) {
    ThrowInvalidArgument(kContext, "loop.scheme", "continuous",
                         "a discrete scheme (euler or rk4); the continuous loop has no step");
  }
  RequirePositive(kContext, "loop.dt", loop.dt);
  RequireShape(kContext, "jacobian", jacobian, jacobian.rows(), jacobian.rows());
  const Eigen::Index size = jacobian.rows();
  const Matrix Z = loop.dt * jacobian;
  const Matrix identity = Matrix::Identity(size, size);
  if (loop.scheme == LoopScheme::kEuler) return identity + Z;
  // I + Z (I + Z/2 (I + Z/3 (I + Z/4))): the degree-4 Taylor polynomial by Horner.
  Matrix R = identity + Z / 4.0;
  R = identity + Z * R / 3.0;
  R = identity + Z * R / 2.0;
  R = identity + Z * R;
  return R;
}

Matrix LoopStepJacobianByFiniteDifference(const ClosedLoopSystem& system, Integrator& integrator,
                                          double t, double dt, const VectorConstRef& z,
                                          double relative_step) {
  constexpr const char* kContext = "LoopStepJacobianByFiniteDifference";
  const int size = system.state_dimension();
  RequireDimension(kContext, "z", z.size(), size);
  RequireFinite(kContext, "z", z);
  RequirePositive(kContext, "dt", dt);
  RequirePositive(kContext, "relative_step", relative_step);
  const Vector no_input(0);
  Matrix jacobian(size, size);
  Vector plus(size), minus(size);
  for (int j = 0; j < size; ++j) {
    const double h = relative_step * std::max(1.0, std::abs(z(j)));
    plus = z;
    minus = z;
    plus(j) += h;
    minus(j) -= h;
    // Divide by the difference as stored, so the rounding of z_j +- h does not bias it.
    const double denominator = plus(j) - minus(j);
    integrator.Advance(system, t, t + dt, no_input, plus);
    integrator.Advance(system, t, t + dt, no_input, minus);
    jacobian.col(j) = (plus - minus) / denominator;
  }
  return jacobian;
}

namespace {

// One sample of the sampled-data loop, as Simulate runs it: the plant over [t, t + h] by the
// loop integrator with u held, u + h u'(t, x, u); central differences of that map.
Matrix SampleJacobianByFiniteDifference(const ClosedLoopCase& spec,
                                        NewtonFlowController& controller, double t,
                                        const VectorConstRef& z, double relative_step) {
  constexpr const char* kContext = "LoopStepJacobianByFiniteDifference";
  const int n = spec.plant->state_dimension();
  const int k = spec.plant->input_dimension();
  RequireDimension(kContext, "z", z.size(), n + k);
  RequireFinite(kContext, "z", z);
  RequirePositive(kContext, "relative_step", relative_step);
  const double h = *spec.simulation.sample_period;
  const std::unique_ptr<Integrator> integrator = MakeIntervalIntegrator(spec.simulation.loop, h);
  Vector rate(k);
  const auto sample = [&](Vector& point) {
    controller.InputRate(t, point.head(n), point.tail(k), rate);
    integrator->Advance(*spec.plant, t, t + h, point.tail(k), point.head(n));
    point.tail(k) += h * rate;
  };
  Matrix jacobian(n + k, n + k);
  Vector plus(n + k), minus(n + k);
  for (int j = 0; j < n + k; ++j) {
    const double step = relative_step * std::max(1.0, std::abs(z(j)));
    plus = z;
    minus = z;
    plus(j) += step;
    minus(j) -= step;
    const double denominator = plus(j) - minus(j);
    sample(plus);
    sample(minus);
    jacobian.col(j) = (plus - minus) / denominator;
  }
  return jacobian;
}

}  // namespace

Matrix LoopStepJacobianByFiniteDifference(const ClosedLoopCase& spec, double t,
                                          const VectorConstRef& z, double relative_step) {
  const std::string context = "LoopStepJacobianByFiniteDifference: ClosedLoopCase " + spec.label;
  if (!spec.plant) ThrowInvalidArgument(context, "plant", "null", "set");
  if (!spec.reference) ThrowInvalidArgument(context, "reference", "null", "set");
  if (!IsFixedStepIntegratorName(spec.simulation.loop.name) || !spec.simulation.loop.step_size) {
    ThrowInvalidArgument(context, "loop", DescribeIntegrator(spec.simulation.loop),
                         "a fixed-step integrator with a step_size");
  }
  Predictor predictor(spec.model ? *spec.model : *spec.plant, spec.predictor);
  NewtonFlowController controller(predictor, *spec.reference, spec.controller);
  if (spec.simulation.sample_period) {
    return SampleJacobianByFiniteDifference(spec, controller, t, z, relative_step);
  }
  const ClosedLoopSystem system(controller, *spec.plant);  // the model predicts, the plant moves
  const std::unique_ptr<Integrator> integrator = MakeIntegrator(spec.simulation.loop);
  return LoopStepJacobianByFiniteDifference(system, *integrator, t, *spec.simulation.loop.step_size,
                                            z, relative_step);
}

}  // namespace lookahead
