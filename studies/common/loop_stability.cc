#include "common/loop_stability.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_system.h"

namespace lookahead {

namespace {

PredictorConfig MakePredictorConfig(const ClosedLoopCase& spec) {
  PredictorConfig config;
  config.horizon = spec.T;
  config.lookahead = spec.lookahead;
  config.derivative_method = spec.sensitivity;
  return config;
}

ControllerConfig MakeControllerConfig(const ClosedLoopCase& spec) {
  ControllerConfig config;
  config.gain = spec.gain;
  config.preview = spec.preview;
  return config;
}

void CheckCase(const ClosedLoopCase& spec, const Vector& z) {
  const std::string context = "ClosedLoopCase " + spec.label;
  if (!spec.plant) ThrowInvalidArgument(context, "plant", "null", "set");
  if (!spec.reference) ThrowInvalidArgument(context, "reference", "null", "set");
  const int size = spec.plant->state_dimension() + spec.plant->input_dimension();
  if (z.size() != size) {
    ThrowInvalidArgument(context, "z.size()", std::to_string(z.size()),
                         "n + k = " + std::to_string(size));
  }
}

double LoopStep(const ClosedLoopCase& spec) {
  if (!IsFixedStepIntegratorName(spec.loop.name) || !spec.loop.step_size) {
    ThrowInvalidArgument("ClosedLoopCase " + spec.label, "loop integrator",
                         DescribeIntegrator(spec.loop), "fixed-step with a step_size");
  }
  return *spec.loop.step_size;
}

}  // namespace

Matrix LoopStepJacobianByDifferences(const ClosedLoopCase& spec, double t, const Vector& z,
                                     double step) {
  CheckCase(spec, z);
  const double dt = LoopStep(spec);
  Predictor predictor(*spec.plant, MakePredictorConfig(spec));
  NewtonFlowController controller(predictor, *spec.reference, MakeControllerConfig(spec));
  ClosedLoopSystem system(controller);
  std::unique_ptr<Integrator> integrator = MakeIntegrator(spec.loop);
  const Vector no_input(0);
  const Eigen::Index size = z.size();
  Matrix jacobian(size, size);
  Vector plus(size), minus(size);
  for (Eigen::Index j = 0; j < size; ++j) {
    plus = z;
    plus(j) += step;
    minus = z;
    minus(j) -= step;
    integrator->Advance(system, t, t + dt, no_input, plus);
    integrator->Advance(system, t, t + dt, no_input, minus);
    // Central difference of one loop step: exact for an affine step map up to rounding.
    jacobian.col(j) = (plus - minus) / (2.0 * step);
  }
  return jacobian;
}

Matrix EulerLoopStepJacobian(const ClosedLoopCase& spec, double t, const Vector& z) {
  CheckCase(spec, z);
  if (spec.loop.name != "euler") {
    ThrowInvalidArgument("ClosedLoopCase " + spec.label, "loop integrator", spec.loop.name,
                         "euler");
  }
  const double dt = LoopStep(spec);
  const int n = spec.plant->state_dimension();
  const int k = spec.plant->input_dimension();
  Predictor predictor(*spec.plant, MakePredictorConfig(spec));
  const Prediction& prediction = predictor.Predict(t, z.head(n), z.tail(k));
  Matrix df_dx(n, n), df_du(n, k);
  spec.plant->DynamicsJacobians(t, z.head(n), z.tail(k), df_dx, df_du);
  const double alpha = spec.gain.Value(t);
  // u' = alpha (dg/du)^{-1} (r - g(x, u)): d/dx = -alpha (dg/du)^{-1} dg/dx, d/du = -alpha I.
  Matrix rate(n + k, n + k);
  rate.topLeftCorner(n, n) = df_dx;
  rate.topRightCorner(n, k) = df_du;
  rate.bottomLeftCorner(k, n) = -alpha * prediction.dg_du.partialPivLu().solve(prediction.dg_dx);
  rate.bottomRightCorner(k, k) = -alpha * Matrix::Identity(k, k);
  return Matrix::Identity(n + k, n + k) + dt * rate;
}

double SpectralRadius(const Matrix& matrix) {
  Eigen::EigenSolver<Matrix> solver(matrix, /*computeEigenvectors=*/false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

std::optional<double> EnvelopeGrowthRate(const std::vector<double>& time,
                                         const std::vector<double>& values, double t_start) {
  std::vector<double> peak_time, peak_log;
  for (std::size_t i = 1; i + 1 < values.size() && i < time.size(); ++i) {
    if (time[i] < t_start) continue;
    const double here = std::abs(values[i]);
    if (here > std::abs(values[i - 1]) && here >= std::abs(values[i + 1])) {
      if (!std::isfinite(here) || !(here > 0.0)) return std::nullopt;
      peak_time.push_back(time[i]);
      peak_log.push_back(std::log(here));
    }
  }
  if (peak_time.size() < 3) return std::nullopt;
  // Least-squares slope of log|v| against t over the peaks.
  const double count = static_cast<double>(peak_time.size());
  double mean_t = 0.0, mean_l = 0.0;
  for (std::size_t i = 0; i < peak_time.size(); ++i) {
    mean_t += peak_time[i] / count;
    mean_l += peak_log[i] / count;
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < peak_time.size(); ++i) {
    sxy += (peak_time[i] - mean_t) * (peak_log[i] - mean_l);
    sxx += (peak_time[i] - mean_t) * (peak_time[i] - mean_t);
  }
  if (!(sxx > 0.0)) return std::nullopt;
  return sxy / sxx;
}

}  // namespace lookahead
