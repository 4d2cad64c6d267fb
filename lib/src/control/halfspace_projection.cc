#include "lookahead/control/halfspace_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/QR>

namespace lookahead {
namespace {

constexpr double kHalfspaceEps = std::numeric_limits<double>::epsilon();

// Row i's scale for the optimality and feasibility tests: the size of the terms of A_i v - b_i.
double HalfspaceRowScale(const MatrixConstRef& A, const VectorConstRef& b, const Vector& v,
                const VectorConstRef& phi, Eigen::Index i) {
  return A.row(i).norm() * (v.norm() + phi.norm()) + std::abs(b(i));
}

}  // namespace

HalfspaceProjectionResult HalfspaceProjection::Solve(const MatrixConstRef& A,
                                                     const VectorConstRef& b,
                                                     const VectorConstRef& phi, Vector& v) {
  const Eigen::Index m = A.rows();
  HalfspaceProjectionResult result;
  gram_.noalias() = A * A.transpose();
  slack_ = b;
  slack_.noalias() -= A * phi;
  mu_.setZero(m);
  trial_.setZero(m);
  passive_.assign(static_cast<std::size_t>(m), false);
  v = phi;
  const int max_iterations = 3 * static_cast<int>(m) + 10;
  std::vector<Eigen::Index> index;
  for (; result.iterations < max_iterations; ++result.iterations) {
    // w = d - Q mu = b - A v: positive entries are violated constraints.
    const Vector w = slack_ - gram_ * mu_;
    Eigen::Index entering = -1;
    double largest = 0.0;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (passive_[static_cast<std::size_t>(i)]) continue;
      const double tolerance = 64.0 * kHalfspaceEps * HalfspaceRowScale(A, b, v, phi, i);
      if (w(i) > tolerance && w(i) > largest) {
        largest = w(i);
        entering = i;
      }
    }
    if (entering < 0) break;
    passive_[static_cast<std::size_t>(entering)] = true;
    // Inner loop: the passive set's unconstrained optimum, stepping back while it is infeasible.
    for (int inner = 0; inner <= static_cast<int>(m); ++inner) {
      index.clear();
      for (Eigen::Index i = 0; i < m; ++i) {
        if (passive_[static_cast<std::size_t>(i)]) index.push_back(i);
      }
      const auto p = static_cast<Eigen::Index>(index.size());
      Matrix block(p, p);
      Vector rhs(p);
      for (Eigen::Index r = 0; r < p; ++r) {
        rhs(r) = slack_(index[r]);
        for (Eigen::Index c = 0; c < p; ++c) block(r, c) = gram_(index[r], index[c]);
      }
      const Vector s = block.completeOrthogonalDecomposition().solve(rhs);
      trial_.setZero();
      for (Eigen::Index r = 0; r < p; ++r) trial_(index[r]) = s(r);
      bool positive = true;
      double step = 1.0;
      for (Eigen::Index i : index) {
        if (trial_(i) <= 0.0) {
          positive = false;
          step = std::min(step, mu_(i) / (mu_(i) - trial_(i)));
        }
      }
      if (positive) {
        mu_ = trial_;
        break;
      }
      mu_ += step * (trial_ - mu_);
      for (Eigen::Index i : index) {
        if (mu_(i) <= 0.0) {
          mu_(i) = 0.0;
          passive_[static_cast<std::size_t>(i)] = false;
        }
      }
    }
    v = phi;
    v.noalias() += A.transpose() * mu_;
  }
  v = phi;
  v.noalias() += A.transpose() * mu_;
  const Vector residual = A * v - b;
  for (Eigen::Index i = 0; i < m; ++i) {
    if (mu_(i) > 0.0) ++result.active_count;
    // Feasibility to rounding: 1e-12 of the row's scale (a few thousand eps).
    if (residual(i) < -1e-12 * std::max(1.0, HalfspaceRowScale(A, b, v, phi, i))) result.feasible = false;
  }
  if (!result.feasible) v = phi;
  return result;
}

}  // namespace lookahead
