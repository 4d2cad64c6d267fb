#pragma once
/// @file
/// Central finite-difference Jacobians, the fallback for plants without analytic ones.

#include <functional>

#include "lookahead/core/types.h"

namespace lookahead {

/// The step for coordinate value z: h = cbrt(eps) * max(1, |z|). Central differences have
/// truncation error O(h^2) and rounding error O(eps / h); this h balances the two.
double CentralDifferenceStep(double z);

/// J(:, j) = (F(z + h_j e_j) - F(z - h_j e_j)) / (2 h_j), with F: R^m -> R^p writing into its
/// second argument. jacobian must be p x m. Allocates two vectors of size p and one of size m.
void CentralDifferenceJacobian(const std::function<void(const VectorConstRef&, VectorRef)>& F,
                               const VectorConstRef& z, Eigen::Index output_size,
                               MatrixRef jacobian);

}  // namespace lookahead
