#include "lookahead/systems/plant.h"

#include "lookahead/systems/finite_difference_jacobian.h"

namespace lookahead {

void Plant::OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const {
  CentralDifferenceJacobian([&](const VectorConstRef& xp, VectorRef out) { Output(xp, out); }, x,
                            output_dimension(), dhdx);
}

}  // namespace lookahead
