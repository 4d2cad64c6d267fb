#include "lookahead/systems/unicycle_point_ahead_plant.h"

#include <cmath>

#include "lookahead/core/validation.h"

namespace lookahead {

namespace {

// The point-ahead mapping at heading theta: the unclipped forward speed and the turn rate.
struct PointAheadCommand {
  double cosine;
  double sine;
  double raw_speed;  // cos(theta) ux + sin(theta) uy, before the speed limit
  double speed;      // raw_speed clipped to [-v_max, v_max]
  bool clipped;      // |raw_speed| > v_max: the speed no longer depends on (theta, u)
  double turn_rate;  // (-sin(theta) ux + cos(theta) uy) / l
};

PointAheadCommand MapPointAhead(double theta, const VectorConstRef& u, double lookahead_distance,
                                double speed_limit) {
  PointAheadCommand command{};
  command.cosine = std::cos(theta);
  command.sine = std::sin(theta);
  command.raw_speed = command.cosine * u[0] + command.sine * u[1];
  command.clipped = std::abs(command.raw_speed) > speed_limit;
  command.speed = command.clipped ? std::copysign(speed_limit, command.raw_speed)
                                  : command.raw_speed;
  command.turn_rate = (-command.sine * u[0] + command.cosine * u[1]) / lookahead_distance;
  return command;
}

}  // namespace

UnicyclePointAheadPlant::UnicyclePointAheadPlant(double lookahead_distance, double speed_limit)
    : lookahead_distance_(lookahead_distance), speed_limit_(speed_limit) {
  constexpr const char* kContext = "UnicyclePointAheadPlant";
  RequirePositive(kContext, "lookahead_distance", lookahead_distance);
  // +infinity means "no limit"; NaN fails the comparison.
  if (!(speed_limit > 0.0)) {
    ThrowInvalidArgument(kContext, "speed_limit", FormatNumber(speed_limit),
                         "> 0 (or +infinity for none)");
  }
}

void UnicyclePointAheadPlant::Dynamics(double /*t*/, const VectorConstRef& x,
                                       const VectorConstRef& u, VectorRef xdot) const {
  const PointAheadCommand command = MapPointAhead(x[2], u, lookahead_distance_, speed_limit_);
  xdot[0] = command.speed * command.cosine;
  xdot[1] = command.speed * command.sine;
  xdot[2] = command.turn_rate;
}

void UnicyclePointAheadPlant::DynamicsJacobians(double /*t*/, const VectorConstRef& x,
                                                const VectorConstRef& u, MatrixRef dfdx,
                                                MatrixRef dfdu) const {
  const PointAheadCommand command = MapPointAhead(x[2], u, lookahead_distance_, speed_limit_);
  const double c = command.cosine;
  const double s = command.sine;
  const double l = lookahead_distance_;
  // d(raw_speed)/dtheta = -s ux + c uy = l omega; the clipped speed is constant in (theta, u).
  const double dspeed_dtheta = command.clipped ? 0.0 : l * command.turn_rate;
  const double dspeed_dux = command.clipped ? 0.0 : c;
  const double dspeed_duy = command.clipped ? 0.0 : s;

  // f depends on the state only through theta.
  dfdx.setZero();
  dfdx(0, 2) = dspeed_dtheta * c - command.speed * s;
  dfdx(1, 2) = dspeed_dtheta * s + command.speed * c;
  // d(omega)/dtheta = (-c ux - s uy) / l = -raw_speed / l (omega is never clipped).
  dfdx(2, 2) = -command.raw_speed / l;

  dfdu(0, 0) = dspeed_dux * c;
  dfdu(0, 1) = dspeed_duy * c;
  dfdu(1, 0) = dspeed_dux * s;
  dfdu(1, 1) = dspeed_duy * s;
  dfdu(2, 0) = -s / l;
  dfdu(2, 1) = c / l;
}

void UnicyclePointAheadPlant::Output(const VectorConstRef& x, VectorRef y) const {
  y[0] = x[0] + lookahead_distance_ * std::cos(x[2]);
  y[1] = x[1] + lookahead_distance_ * std::sin(x[2]);
}

void UnicyclePointAheadPlant::OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const {
  dhdx(0, 0) = 1.0;
  dhdx(0, 1) = 0.0;
  dhdx(0, 2) = -lookahead_distance_ * std::sin(x[2]);
  dhdx(1, 0) = 0.0;
  dhdx(1, 1) = 1.0;
  dhdx(1, 2) = lookahead_distance_ * std::cos(x[2]);
}

}  // namespace lookahead
