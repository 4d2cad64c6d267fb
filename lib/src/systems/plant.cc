#include "lookahead/systems/plant.h"

#include <stdexcept>

#include "lookahead/systems/finite_difference_jacobian.h"

namespace lookahead {

void Plant::OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const {
  CentralDifferenceJacobian([&](const VectorConstRef& xp, VectorRef out) { Output(xp, out); }, x,
                            output_dimension(), dhdx);
}

namespace {

[[noreturn]] void RefuseSecondDerivatives(const Plant& plant, const char* call) {
  throw std::invalid_argument("plant '" + plant.name() + "' has no second derivatives (" +
                              call + "; has_second_derivatives() is false)");
}

}  // namespace

void Plant::DynamicsSecondDerivatives(double /*t*/, const VectorConstRef& /*x*/,
                                      const VectorConstRef& /*u*/, MatrixRef /*d2f*/) const {
  RefuseSecondDerivatives(*this, "DynamicsSecondDerivatives");
}

void Plant::OutputSecondDerivatives(const VectorConstRef& /*x*/, MatrixRef /*d2h*/) const {
  RefuseSecondDerivatives(*this, "OutputSecondDerivatives");
}

}  // namespace lookahead
