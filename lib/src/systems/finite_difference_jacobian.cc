#include "lookahead/systems/finite_difference_jacobian.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lookahead {

double CentralDifferenceStep(double z) {
  static const double kCbrtEpsilon = std::cbrt(std::numeric_limits<double>::epsilon());
  return kCbrtEpsilon * std::max(1.0, std::abs(z));
}

void CentralDifferenceJacobian(const std::function<void(const VectorConstRef&, VectorRef)>& F,
                               const VectorConstRef& z, Eigen::Index output_size,
                               MatrixRef jacobian) {
  Vector perturbed = z;
  Vector plus(output_size);
  Vector minus(output_size);
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    const double h = CentralDifferenceStep(z[j]);
    // Use the representable steps actually taken, so the quotient has no step rounding error.
    perturbed[j] = z[j] + h;
    const double up = perturbed[j];
    F(perturbed, plus);
    perturbed[j] = z[j] - h;
    const double down = perturbed[j];
    F(perturbed, minus);
    perturbed[j] = z[j];
    jacobian.col(j) = (plus - minus) / (up - down);
  }
}

}  // namespace lookahead
