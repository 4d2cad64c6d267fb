#include "lookahead/systems/quadrotor_plant.h"

#include "lookahead/core/validation.h"

namespace lookahead {

QuadrotorPlant::QuadrotorPlant(double mass, double gravity, double drag)
    : mass_(mass), gravity_(gravity), drag_(drag) {
  constexpr const char* kContext = "QuadrotorPlant";
  RequirePositive(kContext, "mass", mass);
  RequireNonNegative(kContext, "gravity", gravity);
  RequireNonNegative(kContext, "drag", drag);
}

void QuadrotorPlant::Output(const VectorConstRef& x, VectorRef y) const {
  y[0] = x[0];
  y[1] = x[1];
  y[2] = x[2];
  y[3] = x[8];
}

void QuadrotorPlant::OutputJacobian(const VectorConstRef& /*x*/, MatrixRef dhdx) const {
  dhdx.setZero();
  dhdx(0, 0) = 1.0;
  dhdx(1, 1) = 1.0;
  dhdx(2, 2) = 1.0;
  dhdx(3, 8) = 1.0;
}

}  // namespace lookahead
