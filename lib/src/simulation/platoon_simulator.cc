#include "lookahead/simulation/platoon_simulator.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/reference.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/platoon_geometry.h"
#include "lookahead/systems/unicycle_point_ahead_plant.h"

namespace lookahead {
namespace {

constexpr double kPlatoonPi = 3.14159265358979323846;
constexpr double kPlatoonNaN = std::numeric_limits<double>::quiet_NaN();

// A reference the platoon sets at every sample from the robots' states (it is not a function
// of time alone); Value ignores t. The controller never reads the derivative.
class HeldPointReference final : public Reference {
 public:
  HeldPointReference() : value_(Vector::Zero(2)) {}
  int dimension() const override { return 2; }
  void Value(double /*t*/, VectorRef r) const override { r = value_; }
  void Derivative(double /*t*/, VectorRef r_dot) const override { r_dot.setZero(); }
  std::string Describe() const override { return "platoon point (set per sample)"; }
  void Set(const Eigen::Vector2d& value) { value_ = value; }

 private:
  Vector value_;
};

// One robot's controller chain: its own predictor, reference and Newton-flow controller.
struct RobotController {
  std::unique_ptr<Predictor> predictor;
  std::unique_ptr<HeldPointReference> reference;
  std::unique_ptr<NewtonFlowController> controller;
};

// A uniform deviate in (0, 1) from the top 53 bits (never 0, so the logarithm is finite).
double OpenUniform(std::mt19937_64& engine) {
  return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
}

// A standard normal deviate by Box-Muller (one per pair of uniforms, for a fixed order).
double StandardNormal(std::mt19937_64& engine) {
  const double u1 = OpenUniform(engine);
  const double u2 = OpenUniform(engine);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPlatoonPi * u2);
}

std::optional<std::string> PlatoonDivergenceReason(const Vector& states, const Vector& inputs,
                                                   double bound) {
  if (!states.allFinite()) return "non-finite state";
  if (!inputs.allFinite()) return "non-finite input";
  const double size = states.lpNorm<Eigen::Infinity>();
  if (size > bound) {
    return "|x|_inf = " + FormatNumber(size) + " above divergence_bound = " + FormatNumber(bound);
  }
  return std::nullopt;
}

}  // namespace

Vector PlatoonInitialStates(const PlatoonConfig& config) {
  ValidatePlatoonConfig(config);
  const int n = config.robot_count;
  const double behind = ChordAngle(config.circle_radius, config.spacing);
  std::mt19937_64 engine(config.seed);
  Vector states(3 * n);
  for (int i = 0; i < n; ++i) {
    const double phi = config.leader_initial_angle - i * behind;
    Eigen::Vector2d point = CirclePoint(config.circle_center, config.circle_radius, phi);
    point.x() += config.position_offset_stddev * StandardNormal(engine);
    point.y() += config.position_offset_stddev * StandardNormal(engine);
    const double heading = phi + 0.5 * kPlatoonPi + config.heading_stddev * StandardNormal(engine);
    // The body sits l behind its steered point along the heading.
    states[3 * i] = point.x() - config.lookahead_distance * std::cos(heading);
    states[3 * i + 1] = point.y() - config.lookahead_distance * std::sin(heading);
    states[3 * i + 2] = heading;
  }
  return states;
}

Eigen::Vector2d LeaderReferencePoint(const PlatoonConfig& config, double t) {
  // Arc length v t on the circle is the angle v t / R.
  return CirclePoint(config.circle_center, config.circle_radius,
                     config.leader_initial_angle + config.leader_speed * t / config.circle_radius);
}

PlatoonResult SimulatePlatoon(const PlatoonConfig& config) {
  return SimulatePlatoon(config, PlatoonInitialStates(config));
}

PlatoonResult SimulatePlatoon(const PlatoonConfig& config, const VectorConstRef& initial_states) {
  constexpr const char* kContext = "SimulatePlatoon";
  ValidatePlatoonConfig(config);
  const int n = config.robot_count;
  RequireDimension(kContext, "initial_states", initial_states.size(), 3 * n);
  RequireFinite(kContext, "initial_states", initial_states);
  const bool ahead = config.preview == ControllerConfig::ReferencePreview::kAhead;
  const double preview_time = ahead ? config.T : 0.0;

  // The robots cap their speed (actuator saturation); the controllers predict with the
  // uncapped model, whose dg/du stays regular (a capped lookahead has dg/du nearly singular
  // once the cap binds over the horizon).
  const UnicyclePointAheadPlant plant(config.lookahead_distance, config.speed_limit);
  const UnicyclePointAheadPlant model(config.lookahead_distance);
  PredictorConfig predictor_config;
  predictor_config.horizon = config.T;
  predictor_config.lookahead = config.lookahead;
  predictor_config.derivative_method = "integrator";
  ControllerConfig controller_config;
  controller_config.gain = GainSchedule(config.alpha);
  // The platoon previews the references itself; the held reference ignores the time read.
  controller_config.preview = ControllerConfig::ReferencePreview::kCurrent;
  std::vector<RobotController> robots(static_cast<std::size_t>(n));
  for (RobotController& robot : robots) {
    robot.predictor = std::make_unique<Predictor>(model, predictor_config);
    robot.reference = std::make_unique<HeldPointReference>();
    robot.controller = std::make_unique<NewtonFlowController>(*robot.predictor, *robot.reference,
                                                              controller_config);
  }
  // One loop integrator serves all robots in turn (same plant, same dimensions).
  std::unique_ptr<Integrator> loop = MakeIntegrator(config.loop);

  const FixedStepGrid grid(0.0, config.t_final,
                           FixedStepSettings{config.sample_period(), std::nullopt});
  const std::int64_t intervals = grid.step_count();
  const auto capacity = static_cast<Eigen::Index>(intervals + 1);

  PlatoonResult result;
  result.robot_count = n;
  result.t_final = config.t_final;
  result.divergence_time = kPlatoonNaN;
  result.time.reserve(static_cast<std::size_t>(capacity));
  result.states.resize(capacity, 3 * n);
  result.points.resize(capacity, 2 * n);
  result.inputs.resize(capacity, 2 * n);
  result.references.resize(capacity, 2 * n);
  result.input_rates = Matrix::Constant(capacity, 2 * n, kPlatoonNaN);
  result.leader_targets.resize(capacity, 2);
  result.pair_distances.resize(capacity, n - 1);
  result.radial_errors.resize(capacity, n);

  Vector states = initial_states;
  Vector inputs = Vector::Zero(2 * n);
  Vector rates = Vector::Zero(2 * n);
  Matrix points(2, n);
  Matrix references(2, n);
  Eigen::Index row = 0;
  double t = 0.0;
  try {
    for (std::int64_t j = 0;; ++j) {
      t = grid.time(j);
      // Record the sample: states, steered points, inputs, the leader's place, pair geometry.
      for (int i = 0; i < n; ++i) plant.Output(states.segment<3>(3 * i), points.col(i));
      result.time.push_back(t);
      result.states.row(row) = states.transpose();
      result.points.row(row) = points.reshaped().transpose();
      result.inputs.row(row) = inputs.transpose();
      result.leader_targets.row(row) = LeaderReferencePoint(config, t).transpose();
      for (int i = 0; i < n; ++i) {
        result.radial_errors(row, i) =
            (points.col(i) - config.circle_center).norm() - config.circle_radius;
        if (i > 0) result.pair_distances(row, i - 1) = (points.col(i) - points.col(i - 1)).norm();
      }
      // All references from the states at t_j, before any robot moves.
      for (int i = 0; i < n; ++i) {
        Eigen::Vector2d target;
        if (i == 0) {
          target = LeaderReferencePoint(config, t + preview_time);
        } else {
          const Eigen::Vector2d predecessor(
              points(0, i - 1) + preview_time * inputs[2 * (i - 1)],
              points(1, i - 1) + preview_time * inputs[2 * (i - 1) + 1]);
          target = PointOnCircleBehind(config.circle_center, config.circle_radius, predecessor,
                                       config.spacing);
        }
        references(0, i) = target.x();
        references(1, i) = target.y();
      }
      result.references.row(row) = references.reshaped().transpose();
      ++row;
      // u_i' = alpha (dg_i/du)^{-1} (r_i - g_i(u_i)) at (t_j, x_i, u_i).
      for (int i = 0; i < n; ++i) {
        RobotController& robot = robots[static_cast<std::size_t>(i)];
        robot.reference->Set(references.col(i));
        robot.controller->InputRate(t, states.segment<3>(3 * i), inputs.segment<2>(2 * i),
                                    rates.segment<2>(2 * i));
      }
      result.input_rates.row(row - 1) = rates.transpose();
      if (j == intervals) break;
      // Plants over [t_j, t_{j+1}] with u_j held; then u_{j+1} = u_j + h_j u_j'.
      const double t_next = grid.time(j + 1);
      for (int i = 0; i < n; ++i) {
        loop->Advance(plant, t, t_next, inputs.segment<2>(2 * i), states.segment<3>(3 * i));
      }
      inputs += (t_next - t) * rates;
      if (auto reason = PlatoonDivergenceReason(states, inputs, config.divergence_bound)) {
        result.diverged = true;
        result.status = RunStatus::kDiverged;
        result.divergence_time = t_next;
        result.divergence_reason = *reason;
        break;
      }
    }
  } catch (const SolverError& error) {
    result.diverged = true;
    result.status = RunStatusOfError(error);
    result.divergence_time = error.time();
    result.divergence_reason = error.what();
  } catch (const SingularJacobianError& error) {
    result.diverged = true;
    result.status = RunStatusOfError(error);
    result.divergence_time = error.time();
    result.divergence_reason = error.what();
  }
  // Keep the recorded rows only.
  const auto keep = static_cast<Eigen::Index>(result.time.size());
  for (Matrix* m : {&result.states, &result.points, &result.inputs, &result.references,
                    &result.input_rates, &result.leader_targets, &result.pair_distances,
                    &result.radial_errors}) {
    m->conservativeResize(keep, Eigen::NoChange);
  }
  result.loop = loop->statistics();
  for (const RobotController& robot : robots) {
    result.lookahead += robot.predictor->lookahead_statistics();
  }
  return result;
}

}  // namespace lookahead
