#pragma once
/// @file
/// A unicycle robot steered through a point ahead of it (platoon, paper Sec. III.C, Eq. 33).

#include <limits>
#include <string>

#include "lookahead/systems/plant.h"

namespace lookahead {

/// State (px, py, theta); input u = (ux, uy), the commanded velocity of the point
/// p = (px + l cos theta, py + l sin theta) a distance l ahead. The point-ahead mapping
///   v = cos(theta) ux + sin(theta) uy,  omega = (-sin(theta) ux + cos(theta) uy) / l
/// drives px' = v cos theta, py' = v sin theta, theta' = omega, which gives p' = u exactly.
/// Output y = p. With a speed limit, v is clipped to [-v_max, v_max] (p' = u then only holds
/// while |v| <= v_max; the Jacobian is that of the clipped map, zero in v beyond the limit).
class UnicyclePointAheadPlant : public Plant {
 public:
  /// @param lookahead_distance l > 0 in metres (0.03 in the paper).
  /// @param speed_limit v_max > 0 in m/s, or +infinity for none.
  /// @throws std::invalid_argument when l <= 0 or speed_limit <= 0 or NaN.
  explicit UnicyclePointAheadPlant(double lookahead_distance = 0.03,
                                   double speed_limit = std::numeric_limits<double>::infinity());

  std::string name() const override { return "unicycle-point-ahead"; }
  int state_dimension() const override { return 3; }
  int input_dimension() const override { return 2; }

  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override;
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override;
  void Output(const VectorConstRef& x, VectorRef y) const override;
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const override;

  /// l, the distance of the steered point ahead of the axle (m).
  double lookahead_distance() const { return lookahead_distance_; }
  /// v_max, the bound on the forward speed (m/s); +infinity for none.
  double speed_limit() const { return speed_limit_; }

 private:
  double lookahead_distance_;
  double speed_limit_;
};

}  // namespace lookahead
