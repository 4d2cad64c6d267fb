#include "lookahead/simulation/quadrotor_path_case.h"

#include <cmath>
#include <numbers>

#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/validation.h"
#include "lookahead/systems/quadrotor_plant.h"

namespace lookahead {

std::string QuadrotorPathName(QuadrotorPath path) {
  switch (path) {
    case QuadrotorPath::kHorizontalCircle: return "horizontal circle";
    case QuadrotorPath::kVerticalCircle: return "vertical circle";
    case QuadrotorPath::kFigureEight: return "figure-eight";
  }
  return "";
}

std::shared_ptr<const Reference> QuadrotorPathReference(QuadrotorPath path, double speed,
                                                        double radius, double height) {
  RequirePositive("quadrotor path", "radius", radius);
  RequireFinite("quadrotor path", "speed", speed);
  RequireFinite("quadrotor path", "height", height);
  const double w = speed / radius;
  Vector offset = (Vector(4) << 0.0, 0.0, height, 0.0).finished();
  Vector amplitude = Vector::Zero(4);
  Vector omega = Vector::Constant(4, w);
  Vector phase = Vector::Zero(4);
  switch (path) {
    case QuadrotorPath::kHorizontalCircle:
      amplitude << radius, radius, 0.0, 0.0;
      phase(0) = std::numbers::pi / 2;  // sin(wt + pi/2) = cos wt
      break;
    case QuadrotorPath::kVerticalCircle:
      amplitude << radius, 0.0, radius, 0.0;
      phase(0) = std::numbers::pi / 2;
      break;
    case QuadrotorPath::kFigureEight:
      amplitude << radius, radius / 2, 0.0, 0.0;
      omega(1) = 2.0 * w;
      break;
  }
  return std::make_shared<const SinusoidReference>(offset, amplitude, omega, phase);
}

namespace {

IntegratorConfig PathRk4Steps(int steps) {
  IntegratorConfig config;
  config.name = "rk4";
  config.step_count = steps;
  return config;
}

}  // namespace

ClosedLoopCase QuadrotorPathCase(const QuadrotorPathSettings& s) {
  const auto plant = std::make_shared<const QuadrotorPlant>();
  ClosedLoopCase c;
  c.label = QuadrotorPathName(s.path) + " " + FormatNumber(s.speed) + " m/s";
  c.plant = plant;
  c.reference = QuadrotorPathReference(s.path, s.speed, s.radius, s.height);
  c.predictor.horizon = s.T;
  c.controller.gain = GainSchedule(s.alpha);
  c.simulation.loop = PathRk4Steps(1);
  c.predictor.lookahead = PathRk4Steps(s.lookahead_steps);
  c.simulation.sample_period = s.sample_period;
  c.simulation.t_final = s.t_final;
  c.error_window = {s.window_start, s.t_final};
  // Hovering on the path at t = 0 with the path's velocity.
  Vector r(4), r_dot(4);
  c.reference->Value(0.0, r);
  c.reference->Derivative(0.0, r_dot);
  c.x0 = Vector::Zero(9);
  c.x0.head(3) = r.head(3);
  c.x0.segment(3, 3) = r_dot.head(3);
  c.x0(8) = r(3);
  c.u0 = (Vector(4) << plant->hover_thrust(), 0.0, 0.0, 0.0).finished();
  return c;
}

}  // namespace lookahead
