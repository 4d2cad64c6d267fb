#include "lookahead/prediction/predictor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_registry.h"
#include "lookahead/systems/finite_difference_jacobian.h"
#include "lookahead/systems/lti_flow.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

constexpr const char* kPredictorContext = "PredictorConfig";

// A fixed-step lookahead given a step size h runs N = T / h steps per prediction (the nearest
// integer when the quotient is one to 64 eps, else its ceiling), set as a step count: over
// [t, t + T] the length (t + T) - t carries a rounding of about eps t, which for large t exceeds
// the grid's 64 eps slack and would add a sliver step to every prediction.
IntegratorConfig LookaheadWithStepCount(const IntegratorConfig& lookahead, double horizon) {
  IntegratorConfig config = lookahead;
  if (IsFixedStepIntegratorName(config.name) && config.step_size) {
    const double quotient = horizon / *config.step_size;
    const double nearest = std::round(quotient);
    const double slack = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, quotient);
    const double count = std::abs(quotient - nearest) <= slack ? nearest : std::ceil(quotient);
    config.step_size.reset();
    config.step_count = static_cast<int>(std::max(1.0, count));
  }
  return config;
}

}  // namespace

void ValidatePredictorConfig(const PredictorConfig& config) {
  RequirePositive(kPredictorContext, "horizon", config.horizon);
  ValidateIntegratorConfig(config.lookahead);
  // A step longer than the horizon would silently become one step of T.
  if (IsFixedStepIntegratorName(config.lookahead.name) && config.lookahead.step_size &&
      *config.lookahead.step_size > config.horizon) {
    ThrowInvalidArgument(kPredictorContext, "lookahead.step_size",
                         FormatNumber(*config.lookahead.step_size),
                         "<= horizon = " + FormatNumber(config.horizon));
  }
  const DerivativeMethod method = ParseDerivativeMethod(config.derivative_method);
  if (config.finite_difference_step) {
    if (method != DerivativeMethod::kFiniteDifference) {
      ThrowInvalidArgument(kPredictorContext, "finite_difference_step",
                           FormatNumber(*config.finite_difference_step),
                           "unset with derivative_method = " + config.derivative_method +
                               " (only finite-difference reads it)");
    }
    RequirePositive(kPredictorContext, "finite_difference_step", *config.finite_difference_step);
  }
}

Predictor::Predictor(const Plant& plant, const PredictorConfig& config)
    : plant_(plant), config_(config), method_(ParseDerivativeMethod(config.derivative_method)) {
  ValidatePredictorConfig(config_);
  const int n = plant_.state_dimension();
  const int k = plant_.input_dimension();
  const int p = plant_.output_dimension();
  if (k < 1) {
    ThrowInvalidArgument(kPredictorContext, "plant input dimension k", std::to_string(k),
                         ">= 1 (plant = " + plant_.name() + ")");
  }
  if (p != k) {
    ThrowInvalidArgument(kPredictorContext, "plant output dimension p", std::to_string(p),
                         "equal to the input dimension k = " + std::to_string(k) +
                             " (the controller inverts a square dg/du; plant = " + plant_.name() +
                             ")");
  }
  // The reference integrator computes in 50 digits on the plant's extended-precision model: a
  // plant written for double only is refused here, not at the first prediction.
  const IntegratorEntry* lookahead = FindIntegratorEntry(config_.lookahead.name);
  if (lookahead && lookahead->needs_extended_precision_model &&
      !plant_.extended_precision_model()) {
    ThrowInvalidArgument(kPredictorContext, "lookahead.name", "\"" + lookahead->name + "\"",
                         "a double-precision integrator for plant \"" + plant_.name() +
                             "\" (written for double only: it has no extended-precision model; "
                             "InvertedPendulumPlant, LtiPlant and expression plants have one)");
  }
  integrator_ = MakeIntegrator(LookaheadWithStepCount(config_.lookahead, config_.horizon));
  prediction_.g.resize(p);
  prediction_.dg_du.resize(p, k);
  prediction_.dg_dx.resize(p, n);
  xi_.resize(n);
  dx_dx0_.resize(n, n);
  dx_du_.resize(n, k);
  dh_dx_.resize(p, n);
  x_perturbed_.resize(n);
  u_perturbed_.resize(k);
  g_plus_.resize(p);
  g_minus_.resize(p);
  if (method_ == DerivativeMethod::kAnalytic) {
    const auto* lti = dynamic_cast<const LtiPlant*>(&plant_);
    if (lti == nullptr) {
      ThrowInvalidArgument(kPredictorContext, "derivative_method", "analytic",
                           "used with an LTI plant (plant = " + plant_.name() + ")");
    }
    const LtiFlow flow = ComputeLtiFlow(*lti, config_.horizon);
    output_transition_ = lti->C() * flow.transition;
    output_input_gain_ = lti->C() * flow.input_gain;
    output_offset_ = lti->C() * flow.offset;
  }
}

const Prediction& Predictor::Predict(double t, const VectorConstRef& x, const VectorConstRef& u,
                                     bool with_state_jacobian) {
  constexpr const char* kPredict = "Predictor::Predict";
  RequireDimension(kPredict, "x", x.size(), plant_.state_dimension());
  RequireDimension(kPredict, "u", u.size(), plant_.input_dimension());
  switch (method_) {
    case DerivativeMethod::kIntegrator:
      PredictIntegrator(t, x, u, with_state_jacobian);
      break;
    case DerivativeMethod::kFiniteDifference:
      PredictFiniteDifference(t, x, u, with_state_jacobian);
      break;
    case DerivativeMethod::kAnalytic:
      RequireFinite(kPredict, "x", x);
      RequireFinite(kPredict, "u", u);
      PredictAnalytic(x, u);
      break;
  }
  if (!with_state_jacobian) {
    prediction_.dg_dx.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return prediction_;
}

void Predictor::PredictValue(double t, const VectorConstRef& x, const VectorConstRef& u,
                             VectorRef g) {
  xi_ = x;
  integrator_->Advance(plant_, t, t + config_.horizon, u, xi_);
  plant_.Output(xi_, g);
}

void Predictor::PredictIntegrator(double t, const VectorConstRef& x, const VectorConstRef& u,
                                  bool with_state_jacobian) {
  xi_ = x;
  if (with_state_jacobian) {
    integrator_->AdvanceWithSensitivities(plant_, t, t + config_.horizon, u, xi_, dx_dx0_,
                                          dx_du_);
  } else {
    integrator_->AdvanceWithInputSensitivity(plant_, t, t + config_.horizon, u, xi_, dx_du_);
  }
  plant_.Output(xi_, prediction_.g);
  plant_.OutputJacobian(xi_, dh_dx_);
  // Chain rule through y = h(xi(t + T)).
  prediction_.dg_du.noalias() = dh_dx_ * dx_du_;
  if (with_state_jacobian) prediction_.dg_dx.noalias() = dh_dx_ * dx_dx0_;
}

double Predictor::DifferenceStep(double z) const {
  if (!config_.finite_difference_step) return CentralDifferenceStep(z);
  return *config_.finite_difference_step * std::max(1.0, std::abs(z));
}

void Predictor::PredictFiniteDifference(double t, const VectorConstRef& x,
                                        const VectorConstRef& u, bool with_state_jacobian) {
  PredictValue(t, x, u, prediction_.g);
  // Central differences; the denominator is the difference of the perturbed coordinates as
  // stored, so the rounding of z +- h does not bias the quotient.
  u_perturbed_ = u;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    const double h = DifferenceStep(u(j));
    const double plus = u(j) + h;
    const double minus = u(j) - h;
    u_perturbed_(j) = plus;
    PredictValue(t, x, u_perturbed_, g_plus_);
    u_perturbed_(j) = minus;
    PredictValue(t, x, u_perturbed_, g_minus_);
    u_perturbed_(j) = u(j);
    prediction_.dg_du.col(j) = (g_plus_ - g_minus_) / (plus - minus);
  }
  if (!with_state_jacobian) return;
  x_perturbed_ = x;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = DifferenceStep(x(j));
    const double plus = x(j) + h;
    const double minus = x(j) - h;
    x_perturbed_(j) = plus;
    PredictValue(t, x_perturbed_, u, g_plus_);
    x_perturbed_(j) = minus;
    PredictValue(t, x_perturbed_, u, g_minus_);
    x_perturbed_(j) = x(j);
    prediction_.dg_dx.col(j) = (g_plus_ - g_minus_) / (plus - minus);
  }
}

void Predictor::PredictAnalytic(const VectorConstRef& x, const VectorConstRef& u) {
  // g = C e^{AT} x + C Gamma_T u + C gamma_T (Eq. 17 with the offset term).
  prediction_.g = output_offset_;
  prediction_.g.noalias() += output_transition_ * x;
  prediction_.g.noalias() += output_input_gain_ * u;
  prediction_.dg_du = output_input_gain_;
  prediction_.dg_dx = output_transition_;
}

}  // namespace lookahead
