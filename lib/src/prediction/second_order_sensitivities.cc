#include "lookahead/prediction/second_order_sensitivities.h"

#include <stdexcept>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr const char* kSecondOrderContext = "SecondOrderSensitivityIntegrator";

void RequireFiniteEntries(const char* name, const VectorConstRef& v) {
  if (!v.allFinite()) {
    ThrowInvalidArgument(kSecondOrderContext, name, "(a non-finite entry)", "finite");
  }
}

}  // namespace

SecondOrderScheme ParseSecondOrderScheme(const std::string& name) {
  if (name == "euler") return SecondOrderScheme::kEuler;
  if (name == "rk4") return SecondOrderScheme::kRk4;
  throw std::invalid_argument(
      "Invalid second-order sensitivity scheme: integrator = " + name +
      "; must be euler or rk4 (the fixed-step schemes whose recursion is differentiated twice)");
}

SecondOrderSensitivityIntegrator::SecondOrderSensitivityIntegrator(const Plant& plant,
                                                                   SecondOrderScheme scheme)
    : plant_(plant),
      scheme_(scheme),
      n_(plant.state_dimension()),
      k_(plant.input_dimension()),
      m_(n_ + k_) {
  if (!plant.has_second_derivatives()) {
    throw std::invalid_argument("Invalid " + std::string(kSecondOrderContext) + ": plant '" +
                                plant.name() +
                                "' has no second derivatives (has_second_derivatives() is false)");
  }
  X_.resize(n_);
  slope_.resize(n_);
  slope_sum_.resize(n_);
  D_.resize(n_, m_);
  K_.resize(n_, m_);
  K_sum_.resize(n_, m_);
  E_.resize(m_, n_ * m_);
  L_.resize(m_, n_ * m_);
  L_sum_.resize(m_, n_ * m_);
  W_.resize(n_, m_);
  V_ = Matrix::Zero(m_, m_);
  V_.bottomRightCorner(k_, k_).setIdentity();  // du/dz = [0 I]
  J_.resize(n_, m_);
  H_.resize(m_, n_ * m_);
  HV_.resize(m_, m_);
}

void SecondOrderSensitivityIntegrator::Stage(double t, const VectorConstRef& u) {
  plant_.DynamicsAndJacobians(t, X_, u, slope_, J_.leftCols(n_), J_.rightCols(k_));
  plant_.DynamicsSecondDerivatives(t, X_, u, H_);
  V_.topRows(n_) = D_;
  K_.noalias() = J_ * V_;
  // d2k_i = sum_c f_x[i, c] E_c + V^T Hf_i V: the contraction on the flattened Hessians.
  Eigen::Map<Matrix> L(L_.data(), m_ * m_, n_);
  const Eigen::Map<const Matrix> E(E_.data(), m_ * m_, n_);
  L.noalias() = E * J_.leftCols(n_).transpose();
  for (int i = 0; i < n_; ++i) {
    HV_.noalias() = H_.middleCols(i * m_, m_) * V_;
    L_.middleCols(i * m_, m_).noalias() += V_.transpose() * HV_;
  }
}

void SecondOrderSensitivityIntegrator::Integrate(double t0, double t1,
                                                 const FixedStepSettings& settings,
                                                 const VectorConstRef& x0,
                                                 const VectorConstRef& u,
                                                 SecondOrderSensitivities& out) {
  RequireFinite(kSecondOrderContext, "t0", t0);
  RequireFinite(kSecondOrderContext, "t1", t1);
  if (!(t1 > t0)) ThrowInvalidArgument(kSecondOrderContext, "t1", FormatNumber(t1), "> t0");
  ValidateFixedStepSettings(settings);
  RequireDimension(kSecondOrderContext, "x0", x0.size(), n_);
  RequireDimension(kSecondOrderContext, "u", u.size(), k_);
  RequireFiniteEntries("x0", x0);
  RequireFiniteEntries("u", u);
  out.x = x0;
  W_.setZero();
  W_.leftCols(n_).setIdentity();
  out.d2x.setZero(m_, n_ * m_);
  const FixedStepGrid grid(t0, t1, settings);
  for (std::int64_t step = 0; step < grid.step_count(); ++step) {
    const double t = grid.time(step);
    const double h = grid.time(step + 1) - t;
    X_ = out.x;
    D_ = W_;
    E_ = out.d2x;
    Stage(t, u);
    if (scheme_ == SecondOrderScheme::kEuler) {
      out.x += h * slope_;
      W_ += h * K_;
      out.d2x += h * L_;
      continue;
    }
    const double half = 0.5 * h;
    slope_sum_ = slope_;
    K_sum_ = K_;
    L_sum_ = L_;
    for (const double a : {half, half}) {  // stages 2 and 3, weight 2
      X_ = out.x + a * slope_;
      D_ = W_ + a * K_;
      E_ = out.d2x + a * L_;
      Stage(t + half, u);
      slope_sum_ += 2.0 * slope_;
      K_sum_ += 2.0 * K_;
      L_sum_ += 2.0 * L_;
    }
    X_ = out.x + h * slope_;
    D_ = W_ + h * K_;
    E_ = out.d2x + h * L_;
    Stage(t + h, u);
    slope_sum_ += slope_;
    K_sum_ += K_;
    L_sum_ += L_;
    out.x += (h / 6.0) * slope_sum_;
    W_ += (h / 6.0) * K_sum_;
    out.d2x += (h / 6.0) * L_sum_;
  }
  out.dx_dx0 = W_.leftCols(n_);
  out.dx_du = W_.rightCols(k_);
}

void SecondOrderSensitivityIntegrator::Integrate(double t0, double t1, int steps,
                                                 const VectorConstRef& x0,
                                                 const VectorConstRef& u,
                                                 SecondOrderSensitivities& out) {
  FixedStepSettings settings;
  settings.step_count = steps;
  Integrate(t0, t1, settings, x0, u, out);
}

SecondOrderSensitivities ComputeSecondOrderSensitivities(const Plant& plant,
                                                         const std::string& scheme, double t0,
                                                         double t1, int steps,
                                                         const VectorConstRef& x0,
                                                         const VectorConstRef& u) {
  SecondOrderSensitivityIntegrator integrator(plant, ParseSecondOrderScheme(scheme));
  SecondOrderSensitivities out;
  integrator.Integrate(t0, t1, steps, x0, u, out);
  return out;
}

}  // namespace lookahead
