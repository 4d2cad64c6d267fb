#include "lookahead/analysis/tracking_lyapunov.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include <Eigen/QR>

#include "lookahead/analysis/tracking_linearization.h"
#include "lookahead/core/interruption.h"
#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr const char* kLyapunovContext = "ComputeTrackingLyapunovExponents";
// |z|_inf beyond this (or a non-finite entry) ends the run as diverged.
constexpr double kDivergence = 1e12;

// The QR accumulation: Q <- qr(M Q).Q with R's diagonal made positive, sums += log R_ii.
class QrAccumulator {
 public:
  explicit QrAccumulator(int size)
      : q_(Matrix::Identity(size, size)), product_(size, size), sums_(Vector::Zero(size)),
        qr_(size, size) {}
  void Step(const MatrixConstRef& jacobian) {
    product_.noalias() = jacobian * q_;
    qr_.compute(product_);
    q_ = qr_.householderQ();
    const auto& r = qr_.matrixQR();
    for (Eigen::Index i = 0; i < sums_.size(); ++i) {
      const double diagonal = r(i, i);
      sums_[i] += std::log(std::abs(diagonal));
      if (diagonal < 0.0) q_.col(i) = -q_.col(i);  // R_ii > 0 with Q's column flipped
    }
  }
  // The exponents, largest first, over a span of `length` seconds.
  Vector Exponents(double length) const {
    Vector lambda = sums_ / length;
    std::sort(lambda.data(), lambda.data() + lambda.size(), std::greater<double>());
    return lambda;
  }

 private:
  Matrix q_, product_;
  Vector sums_;
  Eigen::HouseholderQR<Matrix> qr_;
};

}  // namespace

Vector ConstantStepLyapunovExponents(const MatrixConstRef& jacobian, long long steps, double dt) {
  constexpr const char* kConstant = "ConstantStepLyapunovExponents";
  RequireShape(kConstant, "jacobian", jacobian, jacobian.rows(), jacobian.rows());
  if (steps < 1) ThrowInvalidArgument(kConstant, "steps", std::to_string(steps), ">= 1");
  RequirePositive(kConstant, "dt", dt);
  QrAccumulator qr(static_cast<int>(jacobian.rows()));
  for (long long j = 0; j < steps; ++j) qr.Step(jacobian);
  return qr.Exponents(static_cast<double>(steps) * dt);
}

TrackingLyapunovExponents ComputeTrackingLyapunovExponents(const ClosedLoopCase& spec,
                                                           const std::array<double, 2>& window) {
  TrackingLinearization linearization(spec);
  const double dt = linearization.step();
  if (dt <= 0.0) {  // an adaptive loop has no step map: Step refuses it by name
    Vector next(linearization.dimension());
    Matrix m(linearization.dimension(), linearization.dimension());
    linearization.Step(0.0, Vector::Zero(linearization.dimension()), next, m);
  }
  RequireNonNegative(kLyapunovContext, "window[0]", window[0]);
  if (!(window[1] > window[0]) || !(window[1] <= spec.simulation.t_final)) {
    ThrowInvalidArgument(kLyapunovContext, "window[1]", FormatNumber(window[1]),
                         "> window[0] = " + FormatNumber(window[0]) + " and <= t_final = " +
                             FormatNumber(spec.simulation.t_final));
  }
  const auto first = static_cast<long long>(std::ceil(window[0] / dt - 1e-9));
  const auto last = static_cast<long long>(std::floor(window[1] / dt + 1e-9));
  if (last <= first) {
    ThrowInvalidArgument(kLyapunovContext, "window[1]", FormatNumber(window[1]),
                         "at least one loop step (" + FormatNumber(dt) + " s) after window[0]");
  }
  const int size = linearization.dimension();
  const int n = linearization.state_dimension();
  Vector z(size), next(size);
  z.head(n) = spec.x0.size() ? spec.x0 : Vector::Zero(n);
  z.tail(size - n) = spec.u0.size() ? spec.u0 : Vector::Zero(size - n);
  Matrix jacobian(size, size);
  QrAccumulator qr(size);
  TrackingLyapunovExponents result;
  result.step = dt;
  result.exact_second_derivatives = linearization.exact_second_derivatives();
  result.window_start = static_cast<double>(first) * dt;
  result.window_end = result.window_start;
  for (long long j = 0; j < last; ++j) {
    PollInterruption(kLyapunovContext);
    const double t = static_cast<double>(j) * dt;
    linearization.Step(t, z, next, jacobian);
    if (!next.allFinite() || next.cwiseAbs().maxCoeff() > kDivergence || !jacobian.allFinite()) {
      result.diverged = true;
      break;
    }
    z = next;
    if (j < first) continue;
    qr.Step(jacobian);
    ++result.steps;
    result.window_end = static_cast<double>(j + 1) * dt;
  }
  if (result.steps > 0) {
    result.exponents = qr.Exponents(static_cast<double>(result.steps) * dt);
  }
  return result;
}

}  // namespace lookahead
