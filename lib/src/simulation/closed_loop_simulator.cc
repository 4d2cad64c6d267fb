#include "lookahead/simulation/closed_loop_simulator.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "lookahead/core/errors.h"
#include "lookahead/core/interruption.h"
#include "lookahead/core/validation.h"
#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/simulation/closed_loop_system.h"
#include "lookahead/simulation/interval_integrators.h"
#include "lookahead/simulation/sample_recorder.h"

namespace lookahead {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The reason the state (x, u) at t stops the run, or nothing.
std::optional<std::string> DivergenceReason(const VectorConstRef& x, const VectorConstRef& u,
                                            double bound) {
  if (!x.allFinite() || !u.allFinite()) return std::string("non-finite state");
  const double norm = std::max(x.lpNorm<Eigen::Infinity>(), u.lpNorm<Eigen::Infinity>());
  if (norm > bound) {
    return "|z|_inf = " + FormatNumber(norm) + " above divergence_bound = " +
           FormatNumber(bound);
  }
  return std::nullopt;
}

// Stops the run with InterruptedError at t when the installed interruption check asks to
// (polled once per interval; see interruption.h).
void StopIfInterrupted(double t) {
  if (InterruptionRequested()) {
    throw InterruptedError("Simulate: interrupted at t = " + FormatNumber(t));
  }
}

void MarkDiverged(SimulationResult& result, double t, std::string reason,
                  RunStatus status = RunStatus::kDiverged) {
  result.diverged = true;
  result.status = status;
  result.divergence_time = t;
  result.divergence_reason = std::move(reason);
}

// Runs body(); a SingularJacobianError or SolverError marks the run diverged (at the error's
// time, or fallback_time when the error carries none) instead of propagating.
template <typename Body>
void RunGuarded(SimulationResult& result, const double& fallback_time, Body&& body) {
  try {
    body();
  } catch (const SingularJacobianError& error) {
    MarkDiverged(result, error.time(), error.what(), RunStatusOfError(error));
  } catch (const SolverError& error) {
    MarkDiverged(result, std::isfinite(error.time()) ? error.time() : fallback_time,
                 error.what(), RunStatusOfError(error));
  }
}

// The closed-loop vector field, recording the input rate of the first evaluation at the
// armed (t, z): the loop's own evaluation at a sample's start (Euler's only stage, RK4's k1,
// CVODES' and dopri5's first call) gives that sample's rate, so no extra lookahead is run
// for it.
class RateCapturingSystem final : public OdeSystem {
 public:
  RateCapturingSystem(const ClosedLoopSystem& system, SampleRecorder& recorder, int n, int k)
      : system_(system), recorder_(recorder), k_(k), z_(n + k) {}

  int state_dimension() const override { return system_.state_dimension(); }
  int input_dimension() const override { return system_.input_dimension(); }
  void Dynamics(double t, const VectorConstRef& z, const VectorConstRef& input,
                VectorRef zdot) const override {
    system_.Dynamics(t, z, input, zdot);
    if (armed_ && t == t_ && z == z_) {
      recorder_.SetInputRate(row_, zdot.tail(k_),
                             system_.controller().last_reciprocal_condition());
      armed_ = false;
    }
  }

  // The next evaluation at (t, z) sets row's input rate.
  void Arm(Eigen::Index row, double t, const VectorConstRef& z) {
    row_ = row;
    t_ = t;
    z_ = z;
    armed_ = true;
  }
  // True while the armed evaluation has not happened.
  bool armed() const { return armed_; }

 private:
  const ClosedLoopSystem& system_;
  SampleRecorder& recorder_;
  int k_;
  Vector z_;
  double t_ = 0.0;
  Eigen::Index row_ = 0;
  mutable bool armed_ = false;
};

void SimulatePlain(const Plant& plant, NewtonFlowController& controller,
                   const IntegratorConfig& loop_config,
                   const VectorConstRef& x0, const VectorConstRef& u0,
                   const SimulationConfig& config, SampleRecorder& recorder,
                   SimulationResult& result) {
  const int n = plant.state_dimension();
  const int k = plant.input_dimension();
  const ClosedLoopSystem closed_loop(controller, plant);  // plant: the model unless mismatched
  RateCapturingSystem system(closed_loop, recorder, n, k);
  const FixedStepGrid grid(config.t_initial, config.t_final,
                           FixedStepSettings{config.output_step, std::nullopt});
  const std::int64_t intervals = grid.step_count();
  IntervalIntegrators loop(loop_config, grid);
  Vector z(n + k);
  z << x0, u0;
  Vector z_start(n + k);
  Vector rate(k);
  const Vector no_input(0);
  double t = config.t_initial;
  RunGuarded(result, t, [&] {
    for (std::int64_t i = 0;; ++i) {
      t = grid.time(i);
      StopIfInterrupted(t);
      const Eigen::Index row = recorder.Record(t, z.head(n), z.tail(k));
      if (i == intervals) {  // the last sample: no step follows, one evaluation for its rate
        controller.InputRate(t, z.head(n), z.tail(k), rate);
        recorder.SetInputRate(row, rate, controller.last_reciprocal_condition());
        break;
      }
      const double t_next = grid.time(i + 1);
      z_start = z;
      system.Arm(row, t, z_start);
      loop.For(i).Advance(system, t, t_next, no_input, z);
      if (system.armed()) {  // a scheme whose first evaluation is elsewhere
        controller.InputRate(t, z_start.head(n), z_start.tail(k), rate);
        recorder.SetInputRate(row, rate, controller.last_reciprocal_condition());
      }
      if (auto reason = DivergenceReason(z.head(n), z.tail(k), config.divergence_bound)) {
        MarkDiverged(result, t_next, *reason);
        break;
      }
    }
  });
  result.loop = loop.statistics();
}

void SimulateSampled(const Plant& plant, NewtonFlowController& controller,
                     const IntegratorConfig& loop_config,
                     const VectorConstRef& x0, const VectorConstRef& u0,
                     const SimulationConfig& config, SampleRecorder& recorder,
                     SimulationResult& result) {
  const double h = *config.sample_period;
  const FixedStepGrid grid(config.t_initial, config.t_final, FixedStepSettings{h, std::nullopt});
  const std::int64_t intervals = grid.step_count();
  const auto stride = static_cast<std::int64_t>(std::llround(config.output_step / h));
  IntervalIntegrators loop(loop_config, grid);
  Vector x = x0;
  Vector u = u0;
  Vector rate(plant.input_dimension());
  const MeasurementNoise& noise = config.measurement_noise;
  Vector measured = noise.enabled() ? Vector(x.size()) : Vector();
  // Input delay d: column j % (d + 1) holds u_j once sample j starts; the columns not yet
  // written hold u0, the input before the start.
  const int delay = config.input_delay_samples;
  Matrix past_inputs = delay > 0 ? Matrix(u.replicate(1, delay + 1)) : Matrix();
  double t = config.t_initial;
  RunGuarded(result, t, [&] {
    for (std::int64_t j = 0;; ++j) {
      t = grid.time(j);
      StopIfInterrupted(t);
      const bool record = j % stride == 0 || j == intervals;
      const Eigen::Index row = record ? recorder.Record(t, x, u) : -1;
      // The controller samples (t_j, x_j, u_j) once; u is held over [t_j, t_{j+1}].
      if (noise.enabled()) {
        AddMeasurementNoise(noise, static_cast<std::uint64_t>(j), x, measured);
        controller.InputRate(t, measured, u, rate);
      } else {
        controller.InputRate(t, x, u, rate);
      }
      if (record) recorder.SetInputRate(row, rate, controller.last_reciprocal_condition());
      if (j == intervals) break;
      const double t_next = grid.time(j + 1);
      if (delay > 0) {
        past_inputs.col(j % (delay + 1)) = u;
        loop.For(j).Advance(plant, t, t_next, past_inputs.col((j + 1) % (delay + 1)), x);
      } else {
        loop.For(j).Advance(plant, t, t_next, u, x);
      }
      u += (t_next - t) * rate;
      if (auto reason = DivergenceReason(x, u, config.divergence_bound)) {
        MarkDiverged(result, t_next, *reason);
        break;
      }
    }
  });
  result.loop = loop.statistics();
}

std::int64_t SampleCapacity(const SimulationConfig& config) {
  if (!config.sample_period) {
    return FixedStepGrid(config.t_initial, config.t_final,
                         FixedStepSettings{config.output_step, std::nullopt})
               .step_count() +
           1;
  }
  const std::int64_t samples =
      FixedStepGrid(config.t_initial, config.t_final,
                    FixedStepSettings{*config.sample_period, std::nullopt})
          .step_count();
  const auto stride =
      static_cast<std::int64_t>(std::llround(config.output_step / *config.sample_period));
  return samples / stride + 2;
}

}  // namespace

SimulationResult Simulate(const Plant& plant, NewtonFlowController& controller,
                          const Reference& reference, const VectorConstRef& x0,
                          const VectorConstRef& u0, const SimulationConfig& config) {
  constexpr const char* kContext = "Simulate";
  ValidateSimulationConfig(config);
  const Plant& model = controller.predictor().plant();
  if (&model != &plant && !config.allow_model_mismatch) {
    ThrowInvalidArgument(kContext, "plant", plant.name(),
                         "the plant the controller's predictor was built with (" +
                             model.name() + "), unless allow_model_mismatch is set");
  }
  RequireDimension(kContext, "plant state dimension", plant.state_dimension(),
                   model.state_dimension());
  RequireDimension(kContext, "plant input dimension", plant.input_dimension(),
                   model.input_dimension());
  if (&controller.reference() != &reference) {
    ThrowInvalidArgument(kContext, "reference", reference.Describe(),
                         "the reference the controller was built with (" +
                             controller.reference().Describe() + ")");
  }
  RequireDimension(kContext, "x0", x0.size(), plant.state_dimension());
  RequireDimension(kContext, "u0", u0.size(), plant.input_dimension());
  RequireFinite(kContext, "x0", x0);
  RequireFinite(kContext, "u0", u0);

  const SimulationConfig resolved = ResolveSimulationConfig(config);
  SimulationResult result;
  result.output_step = resolved.output_step;
  result.loop_step_size = resolved.loop.step_size ? *resolved.loop.step_size : kNaN;
  result.t_initial = config.t_initial;
  result.t_final = config.t_final;
  result.divergence_time = kNaN;
  controller.predictor().ResetLookaheadStatistics();
  SampleRecorder recorder(plant, reference, SampleCapacity(resolved), result);
  if (resolved.sample_period) {
    SimulateSampled(plant, controller, resolved.loop, x0, u0, resolved, recorder, result);
  } else {
    SimulatePlain(plant, controller, resolved.loop, x0, u0, resolved, recorder, result);
  }
  recorder.Finish();
  result.lookahead = controller.predictor().lookahead_statistics();
  return result;
}

}  // namespace lookahead
