#pragma once
/// @file
/// The closest point to phi in an intersection of half-spaces, min |v - phi|^2 s.t. A v >= b,
/// by an exact active-set solve (the small least-squares problem of the barrier filter).

#include <vector>

#include "lookahead/core/types.h"

namespace lookahead {

/// The solution of a HalfspaceProjection::Solve.
struct HalfspaceProjectionResult {
  bool feasible = true;     ///< false: the half-spaces have no common point (v is then phi)
  int active_count = 0;     ///< constraints with a positive multiplier
  int iterations = 0;       ///< active-set changes
};

/// Solves min_v |v - phi|^2 s.t. A v >= b (m rows, k columns) through its dual, the
/// non-negative quadratic program min_{mu >= 0} 1/2 mu^T (A A^T) mu - mu^T (b - A phi), by the
/// Lawson-Hanson active-set method: the optimum is v = phi + A^T mu with the KKT conditions
/// mu >= 0, A v >= b, mu_i (A v - b)_i = 0. Each step solves the active rows' system exactly
/// (Eigen's complete orthogonal decomposition, so dependent rows are handled); the method ends
/// after finitely many steps (at most 3 m + 10 here, then it reports what it has). An empty
/// set (e.g. u_1 >= 1 and u_1 <= 0) is reported, not thrown.
///
/// Holds scratch sized for m rows and k columns (reallocated when the sizes change).
class HalfspaceProjection {
 public:
  /// v is resized to k. feasibility is judged to 1e-12 (|A| |v| + |b|) per row.
  HalfspaceProjectionResult Solve(const MatrixConstRef& A, const VectorConstRef& b,
                                  const VectorConstRef& phi, Vector& v);
  /// The multipliers mu of the last Solve (size m).
  const Vector& multipliers() const { return mu_; }

 private:
  Matrix gram_;   // A A^T
  Vector slack_;  // b - A phi
  Vector mu_;
  Vector trial_;
  std::vector<bool> passive_;
};

}  // namespace lookahead
