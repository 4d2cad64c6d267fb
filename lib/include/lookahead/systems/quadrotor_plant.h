#pragma once
/// @file
/// A quadrotor with collective thrust and body rates as inputs, as the flights of the
/// follow-up papers model it; output position and yaw (k = p = 4).

#include <cmath>
#include <string>

#include "lookahead/systems/fixed_size_plant.h"

namespace lookahead {

/// State x = (p, v, eta) in R^9: position p = (px, py, pz) in m (z up), velocity v in m/s, and
/// the attitude as Z-Y-X Euler angles eta = (roll phi, pitch theta, yaw psi) in rad, body to
/// world R = Rz(psi) Ry(theta) Rx(phi). Input u = (thrust F in N, body rates omega = (p, q,
/// r) in rad/s). Dynamics (mass m, gravity g, linear drag d):
///   p' = v,
///   v' = (F / m) R e3 - g e3 - d v,
///   R e3 = (c psi s theta c phi + s psi s phi, s psi s theta c phi - c psi s phi, c theta c phi),
///   eta' = W(phi, theta) omega,  W = [[1, s phi t theta, c phi t theta],
///                                     [0, c phi, -s phi],
///                                     [0, s phi / c theta, c phi / c theta]].
/// Output y = (px, py, pz, psi). Hover: v = 0, phi = theta = 0, any p and psi, u = (m g, 0, 0,
/// 0). The Euler angles are singular at theta = +-pi/2 (gimbal lock; W is not defined there);
/// tracking flights stay far from it. Analytic Jacobians; a FixedSizePlant, so the Euler and
/// RK4 lookaheads run on the inline functions below.
class QuadrotorPlant final : public FixedSizePlant<QuadrotorPlant, 9, 4> {
 public:
  /// @throws std::invalid_argument unless mass > 0, gravity >= 0 and drag >= 0 (finite).
  explicit QuadrotorPlant(double mass = 1.0, double gravity = 9.81, double drag = 0.0);

  std::string name() const override { return "quadrotor"; }

  /// f of the quadrotor (the model in the file's description; see FixedSizePlant).
  template <class X, class U, class Xdot>
  void EvaluateDynamics(double /*t*/, const X& x, const U& u, Xdot& xdot) const {
    const Trig a = Angles(x[6], x[7], x[8]);
    const double accel = u[0] / mass_;
    for (int i = 0; i < 3; ++i) xdot[i] = x[3 + i];
    xdot[3] = accel * a.b1 - drag_ * x[3];
    xdot[4] = accel * a.b2 - drag_ * x[4];
    xdot[5] = accel * a.b3 - gravity_ - drag_ * x[5];
    const double turn = a.sphi * u[2] + a.cphi * u[3];  // s phi q + c phi r
    xdot[6] = u[1] + turn * a.ttheta;
    xdot[7] = a.cphi * u[2] - a.sphi * u[3];
    xdot[8] = turn / a.ctheta;
  }

  /// f with its exact Jacobians df/dx (9 x 9) and df/du (9 x 4).
  template <class X, class U, class Xdot, class DfDx, class DfDu>
  void EvaluateDynamicsAndJacobians(double t, const X& x, const U& u, Xdot& xdot, DfDx& dfdx,
                                    DfDu& dfdu) const {
    EvaluateDynamics(t, x, u, xdot);
    const Trig a = Angles(x[6], x[7], x[8]);
    const double accel = u[0] / mass_;
    for (int r = 0; r < 9; ++r) {
      for (int c = 0; c < 9; ++c) dfdx(r, c) = 0.0;
      for (int c = 0; c < 4; ++c) dfdu(r, c) = 0.0;
    }
    for (int i = 0; i < 3; ++i) {
      dfdx(i, 3 + i) = 1.0;
      dfdx(3 + i, 3 + i) = -drag_;
    }
    // d(R e3)/d(phi, theta, psi), times F / m.
    dfdx(3, 6) = accel * (-a.cpsi * a.stheta * a.sphi + a.spsi * a.cphi);
    dfdx(3, 7) = accel * a.cpsi * a.ctheta * a.cphi;
    dfdx(3, 8) = accel * (-a.spsi * a.stheta * a.cphi + a.cpsi * a.sphi);
    dfdx(4, 6) = accel * (-a.spsi * a.stheta * a.sphi - a.cpsi * a.cphi);
    dfdx(4, 7) = accel * a.spsi * a.ctheta * a.cphi;
    dfdx(4, 8) = accel * (a.cpsi * a.stheta * a.cphi + a.spsi * a.sphi);
    dfdx(5, 6) = -accel * a.ctheta * a.sphi;
    dfdx(5, 7) = -accel * a.stheta * a.cphi;
    dfdu(3, 0) = a.b1 / mass_;
    dfdu(4, 0) = a.b2 / mass_;
    dfdu(5, 0) = a.b3 / mass_;
    // Euler-angle rates: turn = s phi q + c phi r, its phi-derivative dturn = c phi q - s phi r.
    const double turn = a.sphi * u[2] + a.cphi * u[3];
    const double dturn = a.cphi * u[2] - a.sphi * u[3];
    const double sec = 1.0 / a.ctheta;
    dfdx(6, 6) = dturn * a.ttheta;
    dfdx(6, 7) = turn * sec * sec;
    dfdx(7, 6) = -turn;
    dfdx(8, 6) = dturn * sec;
    dfdx(8, 7) = turn * a.ttheta * sec;
    dfdu(6, 1) = 1.0;
    dfdu(6, 2) = a.sphi * a.ttheta;
    dfdu(6, 3) = a.cphi * a.ttheta;
    dfdu(7, 2) = a.cphi;
    dfdu(7, 3) = -a.sphi;
    dfdu(8, 2) = a.sphi * sec;
    dfdu(8, 3) = a.cphi * sec;
  }

  void Output(const VectorConstRef& x, VectorRef y) const override;
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const override;

  /// m, the mass (kg), > 0.
  double mass() const { return mass_; }
  /// g, the gravitational acceleration (m/s^2), >= 0.
  double gravity() const { return gravity_; }
  /// The linear drag coefficient on the velocities (1/s), >= 0.
  double drag() const { return drag_; }
  /// The hover thrust m g.
  double hover_thrust() const { return mass_ * gravity_; }

 private:
  // Sines, cosines and the thrust direction R e3 = (b1, b2, b3) of one attitude.
  struct Trig {
    double sphi, cphi, stheta, ctheta, ttheta, spsi, cpsi, b1, b2, b3;
  };
  static Trig Angles(double phi, double theta, double psi) {
    Trig a{};
    a.sphi = std::sin(phi);
    a.cphi = std::cos(phi);
    a.stheta = std::sin(theta);
    a.ctheta = std::cos(theta);
    a.ttheta = a.stheta / a.ctheta;
    a.spsi = std::sin(psi);
    a.cpsi = std::cos(psi);
    a.b1 = a.cpsi * a.stheta * a.cphi + a.spsi * a.sphi;
    a.b2 = a.spsi * a.stheta * a.cphi - a.cpsi * a.sphi;
    a.b3 = a.ctheta * a.cphi;
    return a;
  }

  double mass_;
  double gravity_;
  double drag_;
};

}  // namespace lookahead
