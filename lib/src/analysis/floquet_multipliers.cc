#include "lookahead/analysis/floquet_multipliers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>

#include <Eigen/LU>

#include "lookahead/analysis/reference_period.h"
#include "lookahead/analysis/tracking_linearization.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/interruption.h"
#include "lookahead/core/validation.h"
#include "lookahead/systems/ode_system.h"

namespace lookahead {
namespace {

constexpr const char* kFloquetContext = "ComputeFloquetMultipliers";
// |z|_inf beyond this (or a non-finite entry) ends a period map as diverged.
constexpr double kFloquetDivergence = 1e12;

// Thrown by VariationalLoop when z leaves the divergence bound, so that the integrator stops
// there instead of following the run to its step limit.
struct PeriodMapDiverged {};

// w = (z, vec M) with z' = F(t, z), M' = DF(t, z) M: the variational equation of the
// continuous loop. Holds the linearisation and scratch: one integrator, one thread (the
// OdeSystem contract's thread safety does not hold for this private system).
class VariationalLoop final : public OdeSystem {
 public:
  explicit VariationalLoop(TrackingLinearization& linearization)
      : linearization_(&linearization), m_(linearization.dimension()), rate_(m_),
        jacobian_(m_, m_) {}
  int state_dimension() const override { return m_ + m_ * m_; }
  int input_dimension() const override { return 0; }
  void Dynamics(double t, const VectorConstRef& w, const VectorConstRef& /*u*/,
                VectorRef wdot) const override {
    if (!(w.head(m_).cwiseAbs().maxCoeff() <= kFloquetDivergence)) throw PeriodMapDiverged{};
    linearization_->Rate(t, w.head(m_), rate_, jacobian_);
    wdot.head(m_) = rate_;
    const Eigen::Map<const Matrix> monodromy(w.data() + m_, m_, m_);
    Eigen::Map<Matrix>(wdot.data() + m_, m_, m_).noalias() = jacobian_ * monodromy;
  }

 private:
  TrackingLinearization* linearization_;
  int m_;
  mutable Vector rate_;
  mutable Matrix jacobian_;
};

// The period map z -> Phi_P(z) and its monodromy, for one of the three loops.
class PeriodMap {
 public:
  PeriodMap(const ClosedLoopCase& spec, const FloquetOptions& options, double period)
      : linearization_(spec), m_(linearization_.dimension()), period_(period) {
    const bool continuous = options.loop == FloquetLoop::kContinuous || linearization_.step() <= 0.0;
    if (options.loop == FloquetLoop::kContinuous && linearization_.sampled()) {
      ThrowInvalidArgument(kFloquetContext, "loop", "continuous",
                           "loop for a case in sampled-data mode (its loop is the sampled one)");
    }
    if (continuous) {
      name_ = "continuous";
      integrator_ = MakeIntegrator(options.loop == FloquetLoop::kContinuous
                                       ? options.continuous_integrator
                                       : spec.simulation.loop);
      system_ = std::make_unique<VariationalLoop>(linearization_);
      w_.resize(m_ + m_ * m_);
      return;
    }
    step_ = linearization_.step();
    name_ = linearization_.sampled() ? "sampled" : spec.simulation.loop.name;
    const double ratio = period / step_;
    steps_ = std::llround(ratio);
    if (steps_ < 1 || std::abs(ratio - static_cast<double>(steps_)) > 1e-9 * ratio) {
      ThrowInvalidArgument(kFloquetContext, "period", FormatNumber(period),
                           "an integer number of " +
                               std::string(linearization_.sampled() ? "samples (sample_period = "
                                                                    : "loop steps (step = ") +
                               FormatNumber(step_) + " s): P / step = " + FormatNumber(ratio));
    }
    next_.resize(m_);
    step_jacobian_.resize(m_, m_);
    product_.resize(m_, m_);
  }

  TrackingLinearization& linearization() { return linearization_; }
  const std::string& name() const { return name_; }
  long long steps() const { return steps_; }
  double step() const { return step_; }

  // z <- Phi_P(z) and monodromy <- dPhi_P/dz; false when the run leaves the divergence bound.
  bool Apply(Vector& z, Matrix& monodromy) {
    monodromy.setIdentity(m_, m_);
    if (system_) {
      w_.head(m_) = z;
      Eigen::Map<Matrix>(w_.data() + m_, m_, m_).setIdentity();
      integrator_->Advance(*system_, 0.0, period_, Vector(), w_);
      z = w_.head(m_);
      monodromy = Eigen::Map<const Matrix>(w_.data() + m_, m_, m_);
      return Bounded(z) && monodromy.allFinite();
    }
    for (long long j = 0; j < steps_; ++j) {
      PollInterruption(kFloquetContext);
      linearization_.Step(static_cast<double>(j) * step_, z, next_, step_jacobian_);
      if (!Bounded(next_) || !step_jacobian_.allFinite()) return false;
      z = next_;
      product_.noalias() = step_jacobian_ * monodromy;
      monodromy = product_;
    }
    return true;
  }

 private:
  static bool Bounded(const Vector& z) {
    return z.allFinite() && z.cwiseAbs().maxCoeff() <= kFloquetDivergence;
  }

  TrackingLinearization linearization_;
  int m_;
  double period_;
  std::string name_;
  long long steps_ = 0;
  double step_ = 0.0;
  std::unique_ptr<Integrator> integrator_;
  std::unique_ptr<VariationalLoop> system_;
  Vector w_, next_;
  Matrix step_jacobian_, product_;
};

// Apply, with a diverging run or a failing solver (singular G_u, an adaptive step failure)
// reported as false.
bool TryApply(PeriodMap& map, Vector& z, Matrix& monodromy) {
  try {
    return map.Apply(z, monodromy);
  } catch (const SolverError&) {
    return false;
  } catch (const SingularJacobianError&) {
    return false;
  } catch (const PeriodMapDiverged&) {
    return false;
  }
}

double PeriodOf(const ClosedLoopCase& spec) {
  const std::optional<double> period = spec.reference ? FindReferencePeriod(*spec.reference)
                                                      : std::nullopt;
  if (!period) {
    ThrowInvalidArgument(kFloquetContext, "reference",
                         spec.reference ? spec.reference->Describe() : "none",
                         "periodic (sinusoids, or sums of sinusoids and constants, with a "
                         "common period) for Floquet multipliers");
  }
  return *period;
}

void ValidateOptions(const ClosedLoopCase& spec, const FloquetOptions& options) {
  if (options.settling_periods < 0) {
    ThrowInvalidArgument(kFloquetContext, "settling_periods",
                         std::to_string(options.settling_periods), ">= 0");
  }
  if (options.max_iterations < 1) {
    ThrowInvalidArgument(kFloquetContext, "max_iterations",
                         std::to_string(options.max_iterations), ">= 1");
  }
  RequirePositive(kFloquetContext, "tolerance", options.tolerance);
  if (!spec.controller.gain.is_constant()) {
    ThrowInvalidArgument(kFloquetContext, "gain", "a ramp",
                         "constant (a time-varying gain makes the loop aperiodic)");
  }
}

// The multipliers of monodromy, largest modulus first.
void SetMultipliers(FloquetMultipliers& result) {
  ComplexVector mu = Eigenvalues(result.monodromy);
  std::sort(mu.data(), mu.data() + mu.size(), [](const auto& a, const auto& b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  result.multipliers = mu;
  result.moduli = mu.cwiseAbs();
}

}  // namespace

const char* FloquetLoopName(FloquetLoop loop) {
  return loop == FloquetLoop::kContinuous ? "continuous" : "loop";
}

void CheckFloquetCase(const ClosedLoopCase& spec, const FloquetOptions& options) {
  ValidateClosedLoopCase(spec);
  ValidateOptions(spec, options);
  const PeriodMap map(spec, options, PeriodOf(spec));
}

FloquetMultipliers ComputeFloquetMultipliers(const ClosedLoopCase& spec,
                                             const FloquetOptions& options) {
  ValidateClosedLoopCase(spec);
  ValidateOptions(spec, options);
  FloquetMultipliers result;
  result.period = PeriodOf(spec);
  PeriodMap map(spec, options, result.period);
  result.loop = map.name();
  result.steps_per_period = map.steps();
  result.step = map.step();
  result.exact_second_derivatives = map.linearization().exact_second_derivatives();
  const int m = map.linearization().dimension();
  const int n = map.linearization().state_dimension();
  Vector start(m);
  start.head(n) = spec.x0.size() ? spec.x0 : Vector::Zero(n);
  start.tail(m - n) = spec.u0.size() ? spec.u0 : Vector::Zero(m - n);
  Vector z = start, image(m);
  Matrix monodromy(m, m);
  result.settled = true;
  for (int period = 0; period < options.settling_periods && result.settled; ++period) {
    result.settled = TryApply(map, z, monodromy);
  }
  if (!result.settled) z = start;
  result.residual = std::numeric_limits<double>::infinity();
  Eigen::FullPivLU<Matrix> lu(m, m);
  for (int iteration = 0;; ++iteration) {
    image = z;
    if (!TryApply(map, image, monodromy)) break;
    result.orbit_state = z;
    result.monodromy = monodromy;
    result.residual = (image - z).cwiseAbs().maxCoeff() / std::max(1.0, z.cwiseAbs().maxCoeff());
    if (result.residual <= options.tolerance) {
      result.orbit_found = true;
      break;
    }
    if (iteration == options.max_iterations) break;
    lu.compute(monodromy - Matrix::Identity(m, m));
    if (!lu.isInvertible()) break;  // a multiplier at 1: the orbit is not isolated
    z -= lu.solve(image - z);
    result.iterations = iteration + 1;
  }
  if (result.monodromy.size() > 0) SetMultipliers(result);
  return result;
}

}  // namespace lookahead
