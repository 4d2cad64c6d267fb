#include "lookahead/control/newton_flow_controller.h"

#include "lookahead/control/integral_barrier_filter.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/name_table.h"
#include "lookahead/core/validation.h"
#include "newton_direction_solver.h"

namespace lookahead {

namespace {

constexpr NamedValue<ControllerConfig::ReferencePreview> kReferencePreviews[] = {
    {"t+T", ControllerConfig::ReferencePreview::kAhead},
    {"t", ControllerConfig::ReferencePreview::kCurrent}};

}  // namespace

const std::vector<std::string>& ReferencePreviewNames() {
  static const std::vector<std::string> kNames = NamesOf(kReferencePreviews);
  return kNames;
}

ControllerConfig::ReferencePreview ParseReferencePreview(const std::string& name) {
  return ParseNamed(kReferencePreviews, name, "ControllerConfig", "preview");
}

std::string ReferencePreviewName(ControllerConfig::ReferencePreview preview) {
  return NameOf(kReferencePreviews, preview);
}

void ValidateControllerConfig(const ControllerConfig& config, int input_dimension) {
  RequireNonNegative("ControllerConfig", "min_reciprocal_condition",
                     config.min_reciprocal_condition);
  ValidateNewtonStepConfig(config.newton);
  ValidateInputLimits(config.input_limits, input_dimension);
}

NewtonFlowController::NewtonFlowController(Predictor& predictor, const Reference& reference,
                                           ControllerConfig config)
    : predictor_(predictor), reference_(reference), config_(config) {
  constexpr const char* kContext = "NewtonFlowController";
  const int k = predictor_.plant().input_dimension();
  RequireDimension(kContext, "reference dimension", reference_.dimension(), k);
  ValidateControllerConfig(config_, k);
  reference_value_.resize(k);
  error_.resize(k);
  reference_rate_.resize(k);
  rhs_.resize(k);
  f_.resize(predictor_.plant().state_dimension());
  solver_ = std::make_unique<internal::NewtonDirectionSolver>(
      k, config_.min_reciprocal_condition, config_.newton);
  if (config_.input_limits.active()) {
    barrier_ = std::make_unique<IntegralBarrierFilter>(
        config_.input_limits, predictor_.plant().state_dimension(), k);
  }
}

NewtonFlowController::~NewtonFlowController() = default;

double NewtonFlowController::PreviewTime(double t) const {
  return config_.preview == ControllerConfig::ReferencePreview::kAhead
             ? t + predictor_.horizon()
             : t;
}

double NewtonFlowController::last_reciprocal_condition() const {
  return solver_->last_reciprocal_condition();
}

namespace {

// A lookahead that fails inside [t, t + T] is the loop's failure at t: the error carries the
// loop time, and its message keeps where the lookahead stopped.
[[noreturn]] void RethrowAtLoopTime(const SolverError& error, double t) {
  throw SolverError(error.scheme(), error.flag_name(), 0, t, error.step(),
                    "in the lookahead from t = " + FormatNumber(t) + ": " + error.what());
}

}  // namespace

const Prediction& NewtonFlowController::PredictAtLoopTime(double t, const VectorConstRef& x,
                                                          const VectorConstRef& u,
                                                          bool with_state_jacobian) {
  try {
    return predictor_.Predict(t, x, u, with_state_jacobian);
  } catch (const SolverError& error) {
    RethrowAtLoopTime(error, t);
  }
}

void NewtonFlowController::InputRate(double t, const VectorConstRef& x, const VectorConstRef& u,
                                     VectorRef u_dot) {
  RequireDimension("NewtonFlowController::InputRate", "u_dot", u_dot.size(), error_.size());
  const bool feedforward = config_.law == ControlLaw::kFeedforward;
  const Prediction& prediction = PredictAtLoopTime(t, x, u, feedforward);
  reference_.Value(PreviewTime(t), reference_value_);
  error_ = reference_value_ - prediction.g;
  if (feedforward) {
    FeedforwardRightHandSide(t, x, u, prediction);
    solver_->Solve(t, prediction.dg_du, rhs_, u_dot);
  } else {
    // u' = alpha(t) (dg/du)^{-1} (r - g): solve, then scale (the paper's arithmetic).
    solver_->Solve(t, prediction.dg_du, error_, u_dot);
    u_dot *= config_.gain.Value(t);
  }
  if (barrier_) {
    if (barrier_->needs_dynamics() && !feedforward) predictor_.plant().Dynamics(t, x, u, f_);
    barrier_->Apply(t, x, u, f_, u_dot);
  }
}

void NewtonFlowController::FeedforwardRightHandSide(double t, const VectorConstRef& x,
                                                    const VectorConstRef& u,
                                                    const Prediction& prediction) {
  reference_.Derivative(PreviewTime(t), reference_rate_);
  predictor_.plant().Dynamics(t, x, u, f_);
  rhs_ = config_.gain.Value(t) * error_ + reference_rate_;
  rhs_.noalias() -= prediction.dg_dx * f_;
}

}  // namespace lookahead
