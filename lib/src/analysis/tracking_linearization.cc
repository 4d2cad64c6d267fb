#include "lookahead/analysis/tracking_linearization.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "lookahead/control/control_law.h"
#include "lookahead/control/newton_step.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/simulation/interval_integrators.h"
#include "lookahead/simulation/simulation_config.h"

namespace lookahead {
namespace {

// The least reciprocal condition of G_u accepted (as LinearizeClosedLoop).
constexpr double kLinearizationMinReciprocalCondition = 1e-14;

void RefuseVariants(const ClosedLoopCase& spec) {
  const std::string context = "TrackingLinearization: case " + spec.label;
  if (spec.controller.law != ControlLaw::kPaper) {
    ThrowInvalidArgument(context, "law", ControlLawName(spec.controller.law),
                         "paper (the feed-forward law's linearisation is not implemented)");
  }
  if (spec.controller.newton.method != NewtonStepConfig::Method::kLu) {
    ThrowInvalidArgument(context, "newton", NewtonStepMethodName(spec.controller.newton.method),
                         "lu (the regularised steps' linearisation is not implemented)");
  }
  if (spec.controller.input_limits.active()) {
    ThrowInvalidArgument(context, "input_limits", "set",
                         "none (the integral-CBF filter's linearisation is not implemented)");
  }
  if (spec.simulation.measurement_noise.enabled()) {
    ThrowInvalidArgument(context, "measurement_noise.standard_deviation",
                         FormatNumber(spec.simulation.measurement_noise.standard_deviation),
                         "0 (a noisy loop has no deterministic step map)");
  }
  if (spec.simulation.input_delay_samples != 0) {
    ThrowInvalidArgument(context, "input_delay_samples",
                         std::to_string(spec.simulation.input_delay_samples),
                         "0 (the delayed loop's state includes past inputs)");
  }
}

bool IsSecondOrderScheme(const std::string& name) { return name == "euler" || name == "rk4"; }

}  // namespace

TrackingLinearization::TrackingLinearization(const ClosedLoopCase& spec) : spec_(spec) {
  ValidateClosedLoopCase(spec);
  RefuseVariants(spec);
  plant_ = spec.plant.get();
  model_ = spec.model ? spec.model.get() : plant_;
  n_ = plant_->state_dimension();
  k_ = plant_->input_dimension();
  p_ = model_->output_dimension();
  const int m = n_ + k_;
  const SimulationConfig simulation = ResolveSimulationConfig(SimulationConfigOf(spec));
  sampled_ = simulation.sample_period.has_value();
  if (sampled_) {
    step_ = *simulation.sample_period;
    sample_integrator_ = MakeIntervalIntegrator(simulation.loop, step_);
  } else if (IsFixedStepIntegratorName(simulation.loop.name)) {
    rk4_loop_ = simulation.loop.name != "euler";
    step_ = simulation.loop.step_size ? *simulation.loop.step_size
                                      : simulation.output_step / *simulation.loop.step_count;
  }
  const IntegratorConfig lookahead =
      IntervalIntegratorConfig(spec.predictor.lookahead, spec.predictor.horizon);
  exact_ = IsSecondOrderScheme(lookahead.name) && spec.predictor.derivative_method != "analytic" &&
           model_->has_second_derivatives();
  if (exact_) {
    second_ = std::make_unique<SecondOrderSensitivityIntegrator>(
        *model_, ParseSecondOrderScheme(lookahead.name));
    lookahead_grid_ = FixedStepSettings{lookahead.step_size, lookahead.step_count};
  } else {
    predictor_ = std::make_unique<Predictor>(*model_, spec.predictor);
    const bool exact_to_rounding =
        IsFixedStepIntegratorName(lookahead.name) || spec.predictor.derivative_method == "analytic";
    difference_step_ = std::cbrt(exact_to_rounding ? std::numeric_limits<double>::epsilon()
                                                   : lookahead.rtol);
  }
  g_.resize(p_);
  e_.resize(p_);
  w_.resize(k_);
  r_.resize(k_);
  phi_.resize(k_);
  f_.resize(n_);
  x_pert_.resize(n_);
  u_pert_.resize(k_);
  stage_.resize(m);
  slope_.resize(m);
  k_sum_.resize(m);
  hx_.resize(p_, n_);
  hh_.resize(n_, p_ * n_);
  s_.resize(n_, m);
  gz_.resize(p_, m);
  hg_.resize(m, p_ * m);
  hs_.resize(n_, m);
  q_.resize(p_, m);
  dphi_.resize(k_, m);
  fx_.resize(n_, n_);
  fu_.resize(n_, k_);
  gu_plus_.resize(p_, k_);
  df_.resize(m, m);
  dk_sum_.resize(m, m);
  dstage_.resize(m, m);
  dk_.resize(m, m);
  lu_ = Eigen::PartialPivLU<Matrix>(k_);
}

TrackingLinearization::~TrackingLinearization() = default;

// g, G_z = dh/dx S and the Hessians of g (hg_, Plant's layout in z) from the second-order
// sensitivities of the lookahead map.
void TrackingLinearization::ExactGDerivatives(double t, const VectorConstRef& x,
                                              const VectorConstRef& u) {
  const int m = n_ + k_;
  second_->Integrate(t, t + spec_.predictor.horizon, lookahead_grid_, x, u, lookahead_);
  model_->Output(lookahead_.x, g_);
  model_->OutputJacobian(lookahead_.x, hx_);
  model_->OutputSecondDerivatives(lookahead_.x, hh_);
  s_.leftCols(n_) = lookahead_.dx_dx0;
  s_.rightCols(k_) = lookahead_.dx_du;
  gz_.noalias() = hx_ * s_;
  // Hess g_i = sum_c dh_i/dx_c Hess xi_c (flattened, one product) + S^T Hess h_i S.
  Eigen::Map<Matrix> hg(hg_.data(), m * m, p_);
  const Eigen::Map<const Matrix> hxi(lookahead_.d2x.data(), m * m, n_);
  hg.noalias() = hxi * hx_.transpose();
  for (int i = 0; i < p_; ++i) {
    hs_.noalias() = hh_.middleCols(i * n_, n_) * s_;
    hg_.middleCols(i * m, m).noalias() += s_.transpose() * hs_;
  }
}

// e = r - g, the LU of G_u and w = G_u^{-1} e.
void TrackingLinearization::SolveLaw(double t) {
  const double preview = spec_.controller.preview == ControllerConfig::ReferencePreview::kAhead
                             ? t + spec_.predictor.horizon
                             : t;
  spec_.reference->Value(preview, r_);
  e_ = r_ - g_;
  lu_.compute(gz_.rightCols(k_));
  const double rcond = lu_.rcond();
  if (!(rcond >= kLinearizationMinReciprocalCondition)) {
    throw SingularJacobianError(t, rcond, kLinearizationMinReciprocalCondition);
  }
  w_ = lu_.solve(e_);
}

// Q[:, a] = (G_u(z + h_a e_a) - G_u(z - h_a e_a)) w / (2 h_a) from the predictor's G_u.
void TrackingLinearization::DifferencedGDerivatives(double t, const VectorConstRef& x,
                                                    const VectorConstRef& u) {
  for (int a = 0; a < n_ + k_; ++a) {
    const double value = a < n_ ? x[a] : u[a - n_];
    const double h = difference_step_ * std::max(1.0, std::abs(value));
    const double plus = value + h;
    const double minus = value - h;
    for (const double point : {plus, minus}) {
      x_pert_ = x;
      u_pert_ = u;
      (a < n_ ? x_pert_[a] : u_pert_[a - n_]) = point;
      const Prediction& prediction = predictor_->Predict(t, x_pert_, u_pert_, false);
      if (point == plus) {
        gu_plus_ = prediction.dg_du;
      } else {
        gu_plus_ -= prediction.dg_du;
      }
    }
    q_.col(a).noalias() = gu_plus_ * w_;
    q_.col(a) /= plus - minus;
  }
}

void TrackingLinearization::LawDerivatives(double t, const VectorConstRef& x,
                                           const VectorConstRef& u) {
  const int m = n_ + k_;
  if (exact_) {
    ExactGDerivatives(t, x, u);
    SolveLaw(t);
    // Q[i, a] = sum_j Hess g_i[n + j, a] w_j.
    for (int i = 0; i < p_; ++i) {
      q_.row(i).noalias() = w_.transpose() * hg_.middleCols(i * m, m).bottomRows(k_);
    }
  } else {
    const Prediction& prediction = predictor_->Predict(t, x, u, true);
    g_ = prediction.g;
    gz_.leftCols(n_) = prediction.dg_dx;
    gz_.rightCols(k_) = prediction.dg_du;
    SolveLaw(t);
    DifferencedGDerivatives(t, x, u);
  }
  const double alpha = spec_.controller.gain.Value(t);
  phi_ = alpha * w_;
  q_ += gz_;
  dphi_.noalias() = lu_.solve(q_);
  dphi_ *= -alpha;
}

void TrackingLinearization::Rate(double t, const VectorConstRef& z, VectorRef rate,
                                 MatrixRef jacobian) {
  const auto x = z.head(n_);
  const auto u = z.tail(k_);
  LawDerivatives(t, x, u);
  plant_->DynamicsAndJacobians(t, x, u, f_, fx_, fu_);
  rate.head(n_) = f_;
  rate.tail(k_) = phi_;
  jacobian.topLeftCorner(n_, n_) = fx_;
  jacobian.topRightCorner(n_, k_) = fu_;
  jacobian.bottomRows(k_) = dphi_;
}

void TrackingLinearization::Step(double t, const VectorConstRef& z, VectorRef z_next,
                                 MatrixRef jacobian) {
  if (sampled_) {
    // The plant over the sample with u held, then u_{j+1} = u_j + h phi(t_j, x_j, u_j).
    const auto u = z.tail(k_);
    LawDerivatives(t, z.head(n_), u);
    z_next = z;
    sample_integrator_->AdvanceWithSensitivities(*plant_, t, t + step_, u, z_next.head(n_),
                                                 jacobian.topLeftCorner(n_, n_),
                                                 jacobian.topRightCorner(n_, k_));
    z_next.tail(k_) += step_ * phi_;
    jacobian.bottomRows(k_) = step_ * dphi_;
    jacobian.bottomRightCorner(k_, k_) += Matrix::Identity(k_, k_);
    return;
  }
  if (step_ <= 0.0) {
    ThrowInvalidArgument("TrackingLinearization: case " + spec_.label, "loop",
                         DescribeIntegrator(spec_.simulation.loop),
                         "euler, rk4 or odeint-rk4 for a step map (an adaptive loop is the "
                         "continuous one: use Rate)");
  }
  const double dt = step_;
  if (!rk4_loop_) {
    Rate(t, z, slope_, df_);
    z_next = z + dt * slope_;
    jacobian = dt * df_;
    jacobian.diagonal().array() += 1.0;
    return;
  }
  // RK4 on z' = F: stage s at Z_s with dZ_s/dz; dk_s/dz = DF(Z_s) dZ_s/dz.
  stage_ = z;
  dstage_.setIdentity();
  const double offsets[4] = {0.0, 0.5 * dt, 0.5 * dt, dt};
  const double weights[4] = {1.0, 2.0, 2.0, 1.0};
  for (int s = 0; s < 4; ++s) {
    Rate(t + offsets[s], stage_, slope_, df_);
    dk_.noalias() = df_ * dstage_;
    if (s == 0) {
      k_sum_ = slope_;
      dk_sum_ = dk_;
    } else {
      k_sum_ += weights[s] * slope_;
      dk_sum_ += weights[s] * dk_;
    }
    if (s == 3) break;
    stage_ = z + offsets[s + 1] * slope_;
    dstage_ = offsets[s + 1] * dk_;
    dstage_.diagonal().array() += 1.0;
  }
  z_next = z + (dt / 6.0) * k_sum_;
  jacobian = (dt / 6.0) * dk_sum_;
  jacobian.diagonal().array() += 1.0;
}

}  // namespace lookahead
